#pragma once
// The isometric stability test (paper section 4.2, Fig. 15) on the arm: the
// elbow held at 90 deg by a stiff joint lock (arm_system.h), at rest for
// 0.3 s; then the extensors' stimulation rises linearly from 0 to 1 over
// 0.3-0.7 s and holds to 1 s; the flexors stay off; gravity off. Run once
// with every muscle an EHTM and once with every muscle the three-element Hill
// baseline (same F_max, curves and activation dynamics). Recorded: the joint
// reaction torque (the lock's torque), and measures of calm.

#include <string>

#include "arm/arm_model.h"
#include "arm/arm_system.h"
#include "experiment/scores.h"
#include "sim/run_simulation.h"

namespace ehtm {

struct IsometricSettings {
  double angle_deg{90};
  double ramp_start_s{0.3}, ramp_end_s{0.7}, end_s{1.0};
  double dt_out_s{0.0005};
  JointLock lock{true, M_PI / 2, 2000.0, 0.5};
  IntegratorSettings integrator{};
};

struct IsometricRun {
  Signal reaction_torque_N_m;
  CalmMeasures calm;
  SimulationStats stats;
};

/// The natural frequency [Hz] of the forearm alone on the lock spring,
/// sqrt(k / I) / (2 pi), I the forearm's moment of inertia about the elbow
/// axis: where a ringing of mechanical origin sits.
double lockNaturalFrequencyHz(const ArmModel& model, const JointLock& lock);

/// `muscle_type` "ehtm" or "hill3" for every muscle of the model.
IsometricRun runIsometric(const ArmModel& model, const std::string& muscle_type,
                          const IsometricSettings& settings);

}  // namespace ehtm
