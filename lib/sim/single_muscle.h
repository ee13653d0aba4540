#pragma once
// One muscle-tendon unit with a prescribed MTU length l_MTU(t) and an
// open-loop stimulation STIM(t), integrated by the same Simbody machinery as
// the arm (MuscleForce, ScheduleClock, runSimulation). Row 0 is the
// initial equilibrium at t = 0 (v_CE = 0, activation at rest).

#include <functional>
#include <vector>

#include "common/field_table.h"
#include "common/piecewise_linear.h"
#include "control/controller.h"
#include "muscle/muscle_parameters.h"
#include "sim/integrator_settings.h"
#include "sim/run_simulation.h"

namespace ehtm {

struct SingleMuscleProtocol {
  PiecewiseLinear l_MTU_m = PiecewiseLinear::constant(0.3);  ///< MTU length [m]
  /// The muscle's controller (control/controller.h): alpha by default, its
  /// stim_open the prescribed STIM; any type, with delays, as in an arm.
  ControllerParameters controller{};
  double duration_s{1.0};
  double dt_out_s{0.001};
  IntegratorSettings integrator{};
};

/// The settings of `ehtm muscle`, one table (each is an option).
const FieldTable<SingleMuscleProtocol>& singleMuscleTable();

struct SingleMuscleRow {
  double t, stim, q, l_CE, v_CE, l_MTU, v_MTU, F_MTU, F_CE, F_PEE, F_SEE, F_SDE;
  double stim_open, stim_feedback, stim_reflex, stim_golgi,
      stim_external;                  ///< STIM's sources [-]
  double l_CE_delayed, v_CE_delayed;  ///< what the feedback read [m], [m/s]
  double F_SEE_delayed;               ///< what the Golgi term read [N]
};

/// The CSV header of SingleMuscleRow, in order (SI units).
const char* singleMuscleCsvHeader();
/// The row's values in the header's order.
std::vector<double> rowValues(const SingleMuscleRow& r);

/// InputError for a bad protocol (names the field), also if the MTU is slack
/// at t = 0. A failure during the run is reported in the stats.
SimulationStats runSingleMuscle(const MuscleParameters& params,
                                const SingleMuscleProtocol& protocol,
                                const std::function<void(const SingleMuscleRow&)>& row);

/// Runs and writes every row as CSV (singleMuscleCsvHeader()); the file is
/// opened first (InputError naming it) and keeps the rows of a run that fails.
SimulationStats runSingleMuscleCsv(const MuscleParameters& params,
                                   const SingleMuscleProtocol& protocol,
                                   const std::string& path);

}  // namespace ehtm
