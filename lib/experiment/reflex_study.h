#pragma once
// The stretch-reflex test (paper section 3.3, Fig. 14: "falling heads"), on
// the arm: the forearm rests on a support at `support_angle_deg` with gravity
// acting to extend the elbow (the arm hangs at the side); at `release_s` the
// support is removed. The flexors run the stretch-reflex controller (Eqs.
// 7-9, reference length taken at the release, threshold omega, delay tau);
// the extensors stay passive. A run with omega < 0 is the passive one (no
// reflex). Measured: the fall (the drop below the support angle where the
// falling forearm is first arrested, i.e. its speed first turns back to
// flexion after the release), the largest drop over the whole run (a
// bang-bang reflex can make the arm bounce and fall again), their times, and
// when the reflex first fired.

#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "common/field_table.h"
#include "experiment/scores.h"
#include "sim/run_simulation.h"

namespace ehtm {

struct ReflexSettings {
  double support_angle_deg{90};
  double release_s{0.3};
  double end_s{1.0};
  double tau_s{0.02};
  /// The thresholds omega of the reflex runs (the paper's 5, 3 and 2 %), each
  /// beside one passive run.
  std::vector<double> thresholds{0.05, 0.03, 0.02};
  /// umat41's variant: once fired, the reflex stays on while the strain is
  /// positive (no chatter around the threshold).
  bool hold_while_stretched{false};
  double dt_out_s{0.001};
  IntegratorSettings integrator{};
};

struct ReflexRun {
  double omega;  ///< < 0: passive
  Signal angle_deg;
  double fall_deg{0}, fall_time_s{-1};  ///< at the first arrest; time < 0: never arrested
  double largest_drop_deg{0}, drop_time_s{0};
  double first_fire_s{-1};  ///< < 0: never
  SimulationStats stats;
  /// Per output: each muscle's STIM and activity.
  std::vector<std::vector<double>> stim, q;
};

/// The settings of `ehtm reflex`, one table.
const FieldTable<ReflexSettings>& reflexTable();
/// The table's ranges, 0 < release_s < end_s, tau_s 0 or at least kMinDelay_s.
void validate(const ReflexSettings& settings, const std::string& context);

ReflexRun runReflex(const ArmModel& model, double omega, const ReflexSettings& settings);

/// "passive" (omega < 0) or "omega_<percent>pct": the run's name in files.
std::string reflexRunName(double omega);

struct ReflexStudy {
  std::vector<ReflexRun> runs;  ///< passive, then each threshold
  std::string markdown;         ///< reflex.md
};

/// The passive run and one per threshold; with `out_dir`, writes
/// reflex_<run>.csv (each as it ends: a failed run keeps its rows),
/// reflex.csv and reflex.md. SimulationError if a run fails.
ReflexStudy runReflexStudy(const ArmModel& model, const ReflexSettings& settings,
                           const std::string& out_dir);

}  // namespace ehtm
