#include "common/cubic_hermite.h"

#include <gtest/gtest.h>

namespace ehtm {
namespace {

// A cubic is reproduced exactly, value and slope, anywhere in the interval.
TEST(CubicHermite, ReproducesACubicAndItsSlope) {
  const auto f = [](double t) { return 0.3 - 1.2 * t + 2.5 * t * t - 0.7 * t * t * t; };
  const auto df = [](double t) { return -1.2 + 5.0 * t - 2.1 * t * t; };
  const double t0 = 0.4, h = 0.25;
  for (double s : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    const CubicHermite p(h, s);
    const double t = t0 + s * h;
    EXPECT_NEAR(p.value(f(t0), df(t0), f(t0 + h), df(t0 + h)), f(t), 1e-14) << s;
    EXPECT_NEAR(p.slope(f(t0), df(t0), f(t0 + h), df(t0 + h)), df(t), 1e-13) << s;
  }
}

TEST(CubicHermite, MatchesTheEndValuesAndSlopes) {
  const CubicHermite start(0.5, 0.0), end(0.5, 1.0);
  EXPECT_DOUBLE_EQ(start.value(1.0, 2.0, 3.0, 4.0), 1.0);
  EXPECT_DOUBLE_EQ(end.value(1.0, 2.0, 3.0, 4.0), 3.0);
  EXPECT_DOUBLE_EQ(start.slope(1.0, 2.0, 3.0, 4.0), 2.0);
  EXPECT_DOUBLE_EQ(end.slope(1.0, 2.0, 3.0, 4.0), 4.0);
}

}  // namespace
}  // namespace ehtm
