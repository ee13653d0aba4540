#pragma once
// The isometric stability test (paper section 4.2, Fig. 15) on the arm: the
// elbow held at `angle_deg` by a stiff joint lock (arm_system.h), at rest
// until ramp_start_s; then the extensors' stimulation rises linearly from 0
// to 1 until ramp_end_s and holds to end_s; the flexors stay off; gravity
// off. Run once with every muscle an EHTM and once with every muscle the
// three-element Hill baseline (same F_max, curves and activation dynamics).
// Recorded: the joint reaction torque (the lock's torque), and measures of
// calm (experiment/scores.h): plateau over the last 0.1 s, overshoot after
// the ramp's start, ripple and ringing after its end.

#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "arm/arm_system.h"
#include "common/field_table.h"
#include "experiment/scores.h"
#include "sim/run_simulation.h"

namespace ehtm {

struct IsometricSettings {
  double angle_deg{90};
  double ramp_start_s{0.3}, ramp_end_s{0.7}, end_s{1.0};
  double dt_out_s{0.0005};
  JointLock lock{true, M_PI / 2, 2000.0, 0.5};  ///< its angle is angle_deg
  IntegratorSettings integrator{};
};

/// The settings of `ehtm isometric` (and of the study from code), one table.
const FieldTable<IsometricSettings>& isometricTable();
/// The table's ranges and ramp_start_s < ramp_end_s < end_s - 0.1 s.
void validate(const IsometricSettings& settings, const std::string& context);

struct IsometricRun {
  Signal reaction_torque_N_m;
  CalmMeasures calm;
  SimulationStats stats;
};

/// The natural frequency [Hz] of the forearm alone on the lock spring,
/// sqrt(k / I) / (2 pi), I the forearm's moment of inertia about the elbow
/// axis: where a ringing of mechanical origin sits.
double lockNaturalFrequencyHz(const ArmModel& model, const JointLock& lock);

/// Every muscle of the model as `muscle_type`.
IsometricRun runIsometric(const ArmModel& model, MuscleType muscle_type,
                          const IsometricSettings& settings);

struct IsometricStudy {
  std::vector<std::pair<MuscleType, IsometricRun>> runs;  ///< EHTM, then three-element
  double lock_frequency_Hz{};
  std::string markdown;  ///< isometric.md
};

/// Both runs; with `out_dir`, writes isometric_<type>.csv (each as it ends:
/// a run that fails keeps its rows), isometric.csv and isometric.md.
/// SimulationError if a run fails.
IsometricStudy runIsometricStudy(const ArmModel& model, const IsometricSettings& settings,
                                 const std::string& out_dir);

}  // namespace ehtm
