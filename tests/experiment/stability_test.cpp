// The isometric stability and stretch-reflex studies (paper sections 3.3, 4.2).

#include <gtest/gtest.h>

#include "test_support.h"

#include <cmath>
#include <string>

#include "experiment/isometric_study.h"
#include "experiment/reflex_study.h"

namespace ehtm {
namespace {

const std::string kModel = test::sourcePath(test::kFemaleArm);

TEST(IsometricStudy, BothMuscleModelsPlateauAlikeAndTheEhtmBarelyRings) {
  const ArmModel model = readArmModel(kModel);
  const IsometricRun ehtm = runIsometric(model, MuscleType::kEhtm, IsometricSettings{});
  const IsometricRun hill3 = runIsometric(model, MuscleType::kHill3, IsometricSettings{});
  ASSERT_FALSE(ehtm.stats.failed) << ehtm.stats.failure;
  ASSERT_FALSE(hill3.stats.failed) << hill3.stats.failure;
  // Same F_max and curves: plateaus of the same order (the EHTM's tendon
  // shortens its fibres a little, so it is slightly lower).
  EXPECT_GT(ehtm.calm.plateau, 10.0);
  EXPECT_NEAR(ehtm.calm.plateau / hill3.calm.plateau, 1.0, 0.05);
  // The lock (2000 N m/rad) and the forearm make a ~30 Hz oscillator that the
  // ramp's corners excite; the EHTM's ringing on it stays below 0.1 % of the
  // plateau (a joint-torque resolution far finer than any measurement).
  EXPECT_LT(ehtm.calm.ringing_peak_to_peak, 1e-3 * ehtm.calm.plateau);
  EXPECT_LT(ehtm.calm.overshoot, 1e-3 * ehtm.calm.plateau);
  std::printf("ringing after the ramp: EHTM %.3e N m (%.0f Hz), three-element %.3e N m\n",
              ehtm.calm.ringing_peak_to_peak, ehtm.calm.dominant_frequency_Hz,
              hill3.calm.ringing_peak_to_peak);
}

// The EHTM's ringing is mechanics, not numerics: it sits at the natural
// frequency of the forearm on the lock spring, sqrt(k / I) / (2 pi) (the
// muscles add little stiffness), doubles when the lock is four times
// stiffer, and does not change when the integrator is made 100 times
// tighter. (The paper's calmer EHTM concerns LS-DYNA's own *MAT_MUSCLE
// elements; this is the ODE of the two models themselves.)
TEST(IsometricStudy, TheEhtmRingingIsTheLockOscillatorAndConverged) {
  const ArmModel model = readArmModel(kModel);
  ASSERT_EQ(model.elbow.axis, (Vec3d{0, 0, 1}));
  ASSERT_EQ(model.elbow.location_m, (Vec3d{0, 0, 0}));
  const ForearmSegment& f = model.forearm;
  const double I = f.inertia_about_com_kg_m2[2][2] +
                   f.mass_kg * (f.com_m[0] * f.com_m[0] + f.com_m[1] * f.com_m[1]);
  // The DFT over the 0.3 s after the ramp resolves 1 / 0.3 s = 3.3 Hz.
  const double resolution_Hz = 1.0 / 0.3;
  IsometricSettings st;
  const IsometricRun base = runIsometric(model, MuscleType::kEhtm, st);
  ASSERT_FALSE(base.stats.failed) << base.stats.failure;
  const double f0 = std::sqrt(st.lock.stiffness_N_m_per_rad / I) / (2 * M_PI);
  EXPECT_NEAR(lockNaturalFrequencyHz(model, st.lock), f0, 1e-12 * f0);
  EXPECT_NEAR(base.calm.dominant_frequency_Hz, f0, 0.6 * resolution_Hz);

  IsometricSettings stiff = st;
  stiff.lock.stiffness_N_m_per_rad *= 4;
  const IsometricRun stiffer = runIsometric(model, MuscleType::kEhtm, stiff);
  EXPECT_NEAR(stiffer.calm.dominant_frequency_Hz, 2 * f0, 0.6 * resolution_Hz);

  IsometricSettings tight = st;
  tight.integrator.accuracy = base.stats.accuracy / 100;
  const IsometricRun converged = runIsometric(model, MuscleType::kEhtm, tight);
  EXPECT_NEAR(base.calm.ringing_peak_to_peak / converged.calm.ringing_peak_to_peak, 1.0,
              0.1);
  std::printf(
      "EHTM ringing %.3e N m at %.0f Hz (lock oscillator %.1f Hz); at 1/100 "
      "the accuracy %.3e N m; lock x4: %.0f Hz\n",
      base.calm.ringing_peak_to_peak, base.calm.dominant_frequency_Hz, f0,
      converged.calm.ringing_peak_to_peak, stiffer.calm.dominant_frequency_Hz);
}

TEST(ReflexStudy, LowerThresholdsFireEarlierAndCatchTheFallSooner) {
  const ArmModel model = readArmModel(kModel);
  ReflexSettings st;
  st.end_s = 0.6;
  double previous_fall = 1e9, previous_drop = 1e9, previous_fire = 1e9;
  for (double omega : {-1.0, 0.05, 0.03, 0.02}) {
    const ReflexRun r = runReflex(model, omega, st);
    ASSERT_FALSE(r.stats.failed) << r.stats.failure;
    ASSERT_GT(r.fall_time_s, 0.0) << "omega " << omega;
    EXPECT_LT(r.fall_deg, previous_fall)
        << "omega " << omega;  // passive > 5 % > 3 % > 2 %
    previous_fall = r.fall_deg;
    EXPECT_LT(r.largest_drop_deg, previous_drop) << "omega " << omega;
    previous_drop = r.largest_drop_deg;
    if (omega < 0) {
      EXPECT_LT(r.first_fire_s, 0.0);
      continue;
    }
    ASSERT_GT(r.first_fire_s, 0.0);
    EXPECT_GE(r.first_fire_s,
              st.release_s + st.tau_s - 1e-12);  // never before t_contr + tau
    EXPECT_LT(r.first_fire_s, previous_fire);
    previous_fire = r.first_fire_s;
  }
}

}  // namespace
}  // namespace ehtm
