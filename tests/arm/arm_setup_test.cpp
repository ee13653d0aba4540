// The elbow's restraints as pure functions (arm/arm_setup.h): the lock is a
// spring-damper towards its angle, the support pushes only below its angle,
// only until its release, and never pulls.

#include "arm/arm_setup.h"

#include <gtest/gtest.h>

namespace ehtm {
namespace {

TEST(ArmSetup, TheLockIsASpringDamperTowardsItsAngle) {
  JointLock lock;
  lock.enabled = true;
  lock.angle_rad = 1.0;
  lock.stiffness_N_m_per_rad = 2000;
  lock.damping_N_m_s_per_rad = 0.5;
  EXPECT_NEAR(lockTorque(lock, 1.01, 0.0), -20.0, 1e-12);
  EXPECT_NEAR(lockTorque(lock, 1.0, 2.0), -1.0, 1e-12);
  EXPECT_NEAR(lockTorque(lock, 0.99, -2.0), 21.0, 1e-12);
  lock.enabled = false;
  EXPECT_EQ(lockTorque(lock, 0.5, 3.0), 0.0);
}

TEST(ArmSetup, TheSupportPushesBelowItsAngleUntilItsReleaseAndNeverPulls) {
  ForearmSupport support;
  support.enabled = true;
  support.angle_rad = 1.0;
  support.release_s = 0.5;
  support.stiffness_N_m_per_rad = 500;
  support.damping_N_m_s_per_rad = 2;
  EXPECT_NEAR(supportTorque(support, 0.99, 0.0, 0.1), 5.0, 1e-12);   // pushes up
  EXPECT_NEAR(supportTorque(support, 0.99, -1.0, 0.1), 7.0, 1e-12);  // and damps the fall
  EXPECT_EQ(supportTorque(support, 0.99, 10.0, 0.1), 0.0);  // rising fast: never pulls
  EXPECT_EQ(supportTorque(support, 1.01, 0.0, 0.1), 0.0);   // above it: free
  EXPECT_EQ(supportTorque(support, 0.99, 0.0, 0.5), 0.0);   // released
  support.enabled = false;
  EXPECT_EQ(supportTorque(support, 0.5, 0.0, 0.0), 0.0);
}

}  // namespace
}  // namespace ehtm
