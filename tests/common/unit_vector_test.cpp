// common/unit_vector.h: any non-zero finite vector gives its direction,
// however large or small its components.

#include "common/unit_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace ehtm {
namespace {

TEST(UnitVector, LargeAndSmallComponentsGiveTheirDirection) {
  for (double scale : {1.0, 1e300, 1e-200, 3e-320}) {
    std::array<double, 3> v{3 * scale, 0, -4 * scale};
    ASSERT_TRUE(normaliseDirection(v)) << scale;
    EXPECT_NEAR(v[0], 0.6, 1e-15) << scale;
    EXPECT_EQ(v[1], 0.0);
    EXPECT_NEAR(v[2], -0.8, 1e-15) << scale;
  }
}

TEST(UnitVector, ZeroAndNonFiniteVectorsAreRefusedAndLeftAsTheyWere) {
  const double inf = std::numeric_limits<double>::infinity();
  for (std::array<double, 3> v :
       {std::array<double, 3>{0, 0, 0}, {inf, 0, 1}, {std::nan(""), 1, 0}}) {
    const std::array<double, 3> before = v;
    EXPECT_FALSE(normaliseDirection(v));
    EXPECT_EQ(std::memcmp(&v, &before, sizeof v), 0);
  }
}

}  // namespace
}  // namespace ehtm
