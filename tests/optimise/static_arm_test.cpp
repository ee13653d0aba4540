#include "optimise/static_arm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "arm_fixtures.h"
#include "common/units.h"

namespace ehtm {
namespace {

// The closed-form stiffness against its definition: minus the central
// difference of the torque over the angle, with every fibre re-equilibrated
// on each side (the arm built at angle +- h), for both muscle types, with and
// without gravity, from rest to co-contraction on both limbs of the arm.
TEST(StaticArm, StiffnessIsMinusTheTorquesCentralDifferenceOverTheAngle) {
  for (MuscleType type : {MuscleType::kEhtm, MuscleType::kHill3}) {
    ArmModel model = test::femaleArm();
    for (ArmMuscle& m : model.muscles) m.type = type;
    const int n = static_cast<int>(model.muscles.size());
    for (double angle_deg : {30.0, 95.0, 140.0}) {
      const double angle = angle_deg * kRadPerDeg, h = 1e-5;
      const StaticArm at(model, angle), below(model, angle - h), above(model, angle + h);
      for (double level : {0.0, 0.05, 0.4, 1.0}) {
        std::vector<double> stim(n);
        for (int i = 0; i < n; ++i) stim[i] = level * (0.5 + 0.5 * (i % 3) / 2.0);
        for (bool gravity : {false, true}) {
          const double fd =
              -(above.torque(stim, gravity) - below.torque(stim, gravity)) / (2 * h);
          const StaticBalance b = at.balance(stim, gravity);
          EXPECT_NEAR(b.stiffness_N_m_per_rad, fd, 1e-5 * (1 + std::fabs(fd)))
              << (type == MuscleType::kEhtm ? "EHTM" : "Hill3") << " at " << angle_deg
              << " deg, STIM level " << level << (gravity ? ", gravity" : "");
          EXPECT_EQ(b.torque_N_m, at.torque(stim, gravity));
        }
      }
    }
  }
}

}  // namespace
}  // namespace ehtm
