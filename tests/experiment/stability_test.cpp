// The isometric stability and stretch-reflex studies (paper sections 3.3, 4.2).

#include <gtest/gtest.h>

#include <string>

#include "experiment/isometric_study.h"
#include "experiment/reflex_study.h"

namespace ehtm {
namespace {

const std::string kModel = std::string(EHTM_SOURCE_DIR) + "/models/viva_female_arm.json";

TEST(IsometricStudy, BothMuscleModelsPlateauAlikeAndTheEhtmBarelyRings) {
  const ArmModel model = readArmModel(kModel);
  const IsometricRun ehtm = runIsometric(model, "ehtm", IsometricSettings{});
  const IsometricRun hill3 = runIsometric(model, "hill3", IsometricSettings{});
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

TEST(ReflexStudy, LowerThresholdsFireEarlierAndCatchTheFallSooner) {
  const ArmModel model = readArmModel(kModel);
  ReflexSettings st;
  st.end_s = 0.6;
  double previous_fall = 1e9, previous_fire = 1e9;
  for (double omega : {-1.0, 0.05, 0.03, 0.02}) {
    const ReflexRun r = runReflex(model, omega, st);
    ASSERT_FALSE(r.stats.failed) << r.stats.failure;
    ASSERT_GT(r.fall_time_s, 0.0) << "omega " << omega;
    EXPECT_LT(r.fall_deg, previous_fall)
        << "omega " << omega;  // passive > 5 % > 3 % > 2 %
    previous_fall = r.fall_deg;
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
