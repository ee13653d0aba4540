#include "arm/calibration.h"

#include <gtest/gtest.h>

#include "arm_fixtures.h"

#include <cmath>
#include <string>

#include "arm/arm_system.h"
#include "muscle/initial_equilibrium.h"

namespace ehtm {
namespace {

// The bundled models carry the offsets of the rule: re-running it gives the
// same offsets, and at each group's calibration angle a fully active fibre
// in equilibrium sits at l_CEopt.
TEST(Calibration, BundledOffsetsFollowTheRule) {
  const ArmModel model = test::femaleArm();
  const CalibrationResult r = calibratePathOffsets(model);
  EXPECT_GE(r.peak_flexor_deg, 80);
  EXPECT_LE(r.peak_flexor_deg, 100);
  EXPECT_GE(r.peak_extensor_deg, 80);
  EXPECT_LE(r.peak_extensor_deg, 100);
  const ArmSystem arm(r.model,
                      ArmSystem::openLoop(std::vector<PiecewiseLinear>(
                          model.muscles.size(), PiecewiseLinear::constant(0.0))));
  SimTK::State s = arm.system().getDefaultState();
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    EXPECT_NEAR(r.model.muscles[i].path_length_offset_m,
                model.muscles[i].path_length_offset_m, 1e-9)
        << model.muscles[i].id;
    const bool flexor = model.muscles[i].function == MuscleFunction::kFlexor;
    const double theta =
        (flexor ? r.theta_c_flexor_deg : r.theta_c_extensor_deg) * M_PI / 180;
    arm.forearm().setOneQ(s, 0, theta);
    arm.system().realize(s, SimTK::Stage::Position);
    MuscleParameters p = model.muscles[i].params;
    p.activation.model = ActivationModel::kConstant;
    p.activation.q = 1.0;
    const FibreEquilibrium eq = solveFibreEquilibrium(
        MuscleModel(p), arm.muscle(static_cast<int>(i)).path().length(s), 1.0);
    EXPECT_NEAR(eq.l_CE, p.l_CEopt, 1e-9) << model.muscles[i].id;
  }
}

}  // namespace
}  // namespace ehtm
