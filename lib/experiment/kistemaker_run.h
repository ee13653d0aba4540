#pragma once
// One run of the Kistemaker study (experiment/kistemaker_protocol.h): a row's
// controllers between the equilibria, the run on an arm, and its score.

#include <functional>
#include <string>
#include <vector>

#include "arm/arm_setup.h"
#include "arm/arm_system.h"
#include "experiment/kistemaker_protocol.h"
#include "experiment/scores.h"
#include "optimise/eps_file.h"
#include "sim/run_simulation.h"

namespace ehtm {

/// The controllers of one run: schedules that switch between the equilibria
/// in the row's command form, with the row's gains. InputError if an
/// intermittent lambda piece is not positive.
ArmSetup kistemakerSetup(const ArmModel& model, const EquilibriumSet& eps,
                         const ControllerRow& row, const KistemakerProtocol& p);

struct KistemakerRun {
  Signal angle_deg, omega_deg_s;
  SimulationStats stats;
};

/// What a parameter study may change in a run beside the model and the
/// protocol (ehtm.study): pre-activation and a load.
struct KistemakerVariation {
  /// Every open-loop stimulation, the start's included, times this [-]
  /// (clipped to [0, 1] like every STIM): the pre-activation of Bayer et al.
  double stimulation_scale{1.0};
  double elbow_load_N_m{0.0};  ///< a constant torque about the elbow (+ flexion) [N m]
};

/// What runKistemaker does before it integrates: the variation, the setup,
/// the system and its start, each checked (InputError; NoFibreEquilibrium
/// or SimulationError where the start has no fibre equilibrium).
void checkKistemaker(const ArmModel& model, const EquilibriumSet& eps,
                     const ControllerRow& controller, const KistemakerProtocol& p,
                     const KistemakerVariation& variation = {});

/// Runs one arm under one controller; `row` gets every output state.
KistemakerRun runKistemaker(
    const ArmModel& model, const EquilibriumSet& eps, const ControllerRow& controller,
    const KistemakerProtocol& p,
    const std::function<void(const ArmSystem&, const SimTK::State&)>& row,
    const KistemakerVariation& variation = {});

struct KistemakerScore {
  double mse_deg2;
  std::vector<double> peak_velocity_deg_s;  ///< per step
  std::vector<double> settling_time_s;      ///< per step; < 0: never settled
};

/// The reference's peak angular velocity on each step [deg/s], by finite
/// differences of its samples (375 deg/s for a 50 deg, 0.25 s minimum-jerk step).
std::vector<double> referencePeakVelocities(const Signal& reference,
                                            const KistemakerProtocol& p);

KistemakerScore scoreRun(const KistemakerRun& run, const Signal& reference,
                         const KistemakerProtocol& p);

/// One column of a score, for every table and output of it (table.md and
/// table.csv, the tuner's tables, Python's samples, the study's outputs).
struct ScoreColumn {
  enum class Kind { kMse, kPeakVelocity, kSettlingTime };
  Kind kind;
  std::string name;   ///< mse_deg2, peak_velocity_step<k>_deg_s, settling_time_step<k>_s
  std::string title;  ///< "MSE (deg^2)", "peak velocity step <k> (deg/s)", "settling step
                      ///< <k> (s)"
  double value;       ///< NaN: no such step, or never settled
};
/// The columns of a score over `steps` steps, in table order: the MSE, each
/// step's peak velocity, each step's settling time.
std::vector<ScoreColumn> scoreColumns(const KistemakerScore& s, std::size_t steps);
/// Their names for a protocol of `steps` steps.
std::vector<std::string> scoreColumnNames(std::size_t steps);

}  // namespace ehtm
