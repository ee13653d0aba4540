#pragma once
// The fast elbow movements of Kistemaker et al. (2006), as in the paper's
// section 3.2: the arm rests at the first equilibrium (45 deg); at the switch
// times the controllers switch to the next equilibria (95 deg at 0 s, 145 deg
// at 1.5 s); the run ends at 3 s. Controllers: alpha (the equilibria's
// stimulations), lambda (their fibre lengths as targets), and both hybrids.
// The stimulations switch at once; the targets shift linearly over
// lambda_shift_duration_s (a virtual trajectory, so dlambda/dt enters Eq. 4).
// Scored against a reference trajectory: a documented reconstruction
// (minimum-jerk steps, experiments/kistemaker2006/README.md) unless the user
// gives measured data.

#include <functional>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "control/controller.h"
#include "experiment/minimum_jerk.h"
#include "experiment/scores.h"
#include "optimise/eps_file.h"
#include "optimise/equilibrium_search.h"
#include "sim/run_simulation.h"

namespace ehtm {

struct KistemakerProtocol {
  double start_angle_deg{45};
  std::vector<double> target_angles_deg{95, 145};
  std::vector<double> switch_times_s{0.0, 1.5};
  double end_time_s{3.0};
  double dt_out_s{0.001};
  double kp{3.0};
  double kd_s{1.0};
  double delay_s{0.0};
  double movement_duration_s{0.25};  ///< of each reference step
  /// Duration of each shift of the lambda targets [s]: 0 switches them
  /// (dlambda/dt = 0 but at the switch); > 0 moves them linearly from the
  /// switch time, so that Eq. 4's speed term acts on v_CE - dlambda/dt.
  double lambda_shift_duration_s{0.0};
  double settling_band_deg{2.0};
  double score_dt_s{0.001};  ///< MSE grid
  Criterion criterion{Criterion::kStiffness};
  unsigned seed{1};
  int starts{6};
  double t1_s{1.0};
  int transfer_iterations{3};
  IntegratorSettings integrator{};

  /// start, then the targets: the equilibria the study needs.
  std::vector<double> equilibriumAngles() const;
};

/// InputError naming the file and the field.
KistemakerProtocol readKistemakerProtocol(const std::string& path);

/// The optimisation of the study's equilibria as the protocol sets it
/// (criterion, seed, starts, t1); threads and progress are the caller's.
SearchOptions kistemakerSearchOptions(const KistemakerProtocol& p);

MinimumJerkTrajectory referenceTrajectory(const KistemakerProtocol& p);
/// The reference sampled on the protocol's output grid.
Signal referenceSignal(const KistemakerProtocol& p);
/// A measured reference, CSV with a header and columns t [s], angle_deg.
Signal readReferenceCsv(const std::string& path);
void writeReferenceCsv(const Signal& reference, const std::string& path);

/// The controllers of one run: schedules that switch between the equilibria.
ArmSetup kistemakerSetup(const ArmModel& model, const EpsFile& eps, ControllerType type,
                         const KistemakerProtocol& p);

struct KistemakerRun {
  Signal angle_deg, omega_deg_s;
  SimulationStats stats;
};

/// Runs one arm under one controller; `row` gets every output state.
KistemakerRun runKistemaker(
    const ArmModel& model, const EpsFile& eps, ControllerType type,
    const KistemakerProtocol& p,
    const std::function<void(const ArmSystem&, const SimTK::State&)>& row);

struct KistemakerScore {
  double mse_deg2;
  std::vector<double> peak_velocity_deg_s;  ///< per step
  std::vector<double> settling_time_s;      ///< per step; < 0: never settled
};

KistemakerScore scoreRun(const KistemakerRun& run, const Signal& reference,
                         const KistemakerProtocol& p);

}  // namespace ehtm
