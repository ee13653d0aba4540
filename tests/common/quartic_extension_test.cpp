#include "common/quartic_extension.h"

#include <gtest/gtest.h>

#include "common/cubic_hermite.h"

namespace ehtm {
namespace {

TEST(QuarticExtension, MeetsBothEndsValuesAndSlopesWhateverItsLastTerm) {
  const double h = 0.3, y0 = 1.2, dy0 = -0.7, y1 = 0.4, dy1 = 2.5;
  for (double r5 : {0.0, 0.013, -2.0}) {
    const QuarticExtension q(h, y0, dy0, y1, dy1, r5);
    EXPECT_DOUBLE_EQ(q.value(0), y0);
    EXPECT_DOUBLE_EQ(q.value(1), y1);
    EXPECT_NEAR(q.slope(0), dy0, 1e-14);
    EXPECT_NEAR(q.slope(1), dy1, 1e-14);
  }
}

// Without its last term it is the cubic Hermite; its slope is the central
// difference of its value.
TEST(QuarticExtension, IsTheCubicHermiteWithoutItsLastTermAndItsSlopeIsItsDerivative) {
  const double h = 0.3, y0 = 1.2, dy0 = -0.7, y1 = 0.4, dy1 = 2.5;
  const QuarticExtension cubic(h, y0, dy0, y1, dy1, 0.0), quartic(h, y0, dy0, y1, dy1, 0.4);
  for (double s : {0.1, 0.37, 0.5, 0.9}) {
    const CubicHermite p(h, s);
    EXPECT_NEAR(cubic.value(s), p.value(y0, dy0, y1, dy1), 1e-14);
    EXPECT_NEAR(cubic.slope(s), p.slope(y0, dy0, y1, dy1), 1e-13);
    const double ds = 1e-6;
    EXPECT_NEAR(quartic.slope(s), (quartic.value(s + ds) - quartic.value(s - ds)) / (2 * ds * h),
                1e-8);
  }
}

}  // namespace
}  // namespace ehtm
