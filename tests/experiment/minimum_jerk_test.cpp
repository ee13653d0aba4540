#include "experiment/minimum_jerk.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ehtm {
namespace {

TEST(MinimumJerk, EndpointsZeroVelocityAndAccelerationAndPeakVelocity) {
  const MinimumJerkStep s{0.5, 0.25, 45.0, 95.0};
  EXPECT_DOUBLE_EQ(minimumJerk(s, 0.5), 45.0);
  EXPECT_DOUBLE_EQ(minimumJerk(s, 0.75), 95.0);
  EXPECT_DOUBLE_EQ(minimumJerk(s, 0.0), 45.0);
  EXPECT_DOUBLE_EQ(minimumJerk(s, 2.0), 95.0);
  EXPECT_NEAR(minimumJerk(s, 0.625), 70.0, 1e-12);  // symmetric about the midpoint
  const double h = 1e-6;
  for (double t : {0.5, 0.75}) {
    EXPECT_NEAR(minimumJerkVelocity(s, t), 0.0, 1e-12);
    // Acceleration by a central difference of the velocity. The velocity is
    // 30 A/D s^2 near the ends, so the estimate is (30 A / D^3) h / 2 = 2.4e4 h:
    // it vanishes with h, as a zero acceleration must.
    for (double ha : {1e-6, 1e-8}) {
      const double a =
          (minimumJerkVelocity(s, t + ha) - minimumJerkVelocity(s, t - ha)) / (2 * ha);
      EXPECT_NEAR(std::fabs(a), 30 * 50.0 / (0.25 * 0.25 * 0.25) * ha / 2, 1e-6);
    }
  }
  EXPECT_NEAR(minimumJerkVelocity(s, 0.625), 1.875 * 50.0 / 0.25, 1e-9);
  // The velocity is the derivative of the position.
  for (double t : {0.55, 0.6, 0.7}) {
    EXPECT_NEAR(minimumJerkVelocity(s, t),
                (minimumJerk(s, t + h) - minimumJerk(s, t - h)) / (2 * h), 1e-4);
  }
}

TEST(MinimumJerk, TrajectoryChainsSteps) {
  const MinimumJerkTrajectory traj(45.0,
                                   {{0.0, 0.25, 45.0, 95.0}, {1.5, 0.25, 95.0, 145.0}});
  EXPECT_DOUBLE_EQ(traj.value(-1.0), 45.0);
  EXPECT_DOUBLE_EQ(traj.value(1.0), 95.0);
  EXPECT_DOUBLE_EQ(traj.value(3.0), 145.0);
  EXPECT_NEAR(traj.velocity(1.625), 375.0, 1e-9);
  EXPECT_THROW(MinimumJerkTrajectory(0.0, {{0.0, 1.0, 0, 1}, {0.5, 1.0, 1, 2}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ehtm
