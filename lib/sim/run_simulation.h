#pragma once
// Runs a prepared system from an initial state to an end time, reporting the
// state at every output time (row 0 at the start). A failure of the
// integrator (anything its steps and the system's realizations throw, but an
// InputError), or a non-finite state, ends the run: the rows reported before
// it stand, and the returned stats say when and why. Anything else (an
// exception from the output callback or a hook, an InputError) propagates:
// it is not a failed simulation. The step is limited as the clock says
// (ScheduleClock::limitStep), and an accuracy of 0 is the default for a
// system with or without a delayed feedback (IntegratorSettings::accuracyFor,
// the clock's delayedFeedback). Bounded: a fixed step or an output grid that
// needs more than the integrator's max_steps, or outputs beyond
// kMaxOutputValues, is an InputError up front; a run that passes max_steps or
// max_wall_s fails; interruptRequested() (common/interrupt.h) throws
// Interrupted out of it.

#include <Simbody.h>

#include <functional>
#include <string>
#include <vector>

#include "sim/integrator_settings.h"
#include "sim/schedule_clock.h"

namespace ehtm {

struct SimulationStats {
  double simulated_time_s{};  ///< time reached [s]
  double wall_time_s{};
  long steps{};  ///< integrator steps taken
  /// Right-hand-side evaluations: system realizations, or evaluations of a
  /// direct right-hand side (DirectRightHandSide).
  long realizations{};
  /// The error control's accuracy the run used (the settings', or the
  /// default for its system: IntegratorSettings::accuracyFor) [-].
  double accuracy{};
  bool failed{false};
  std::string failure;  ///< what went wrong, with the time
};

/// Called at each output time with the state realized to RunHooks::output_stage
/// (Stage::Dynamics unless lowered).
using OutputCallback = std::function<void(const SimTK::State&)>;

/// Drives the integrator step by step (not through SimTK::TimeStepper, which
/// would end a step at every output time): only the clock's breakpoints end a
/// step. Output states between steps are cubic Hermite interpolants of y from
/// the two step ends (third order, like Simbody's own interpolation, which
/// would copy a whole State per output), written into one scratch State. At a
/// breakpoint that is also an output time the row shows the state after the
/// switch.
/// Columns of y that one finite difference perturbs together when the
/// Rosenbrock-W method estimates its matrix (IntegratorKind::kRosenbrockW):
/// rows[j] lists the rows that column j's change is read from (empty: all
/// rows). A row that no column of the group claims is left out (0), which
/// the W-method allows (its order holds for any matrix; ode/rosenbrock_w.h).
struct JacobianGroup {
  std::vector<int> columns;
  std::vector<std::vector<int>> rows;
};

/// Groups that perturb the k-th of each element's own columns at once (the
/// k-th state of every muscle), each read from its element's columns' rows
/// only: one group per k up to the longest list in `own`.
std::vector<JacobianGroup> ownStateGroups(const std::vector<std::vector<int>>& own);

/// Rows that columns reach only through one element's tension (a muscle's
/// states pulling on the bodies), for the same matrix: the entry of each
/// column in rows[k] is gains[k] * d tension / d y_column, the tension read
/// from the realized perturbed state, the gains (d ydot[rows[k]] / d tension)
/// from the base state. This recovers what a group's shared rows lose, at no
/// extra evaluation.
struct JacobianTension {
  std::vector<int> columns;
  std::vector<int> rows;
  std::function<double(const SimTK::State&)> tension;  ///< needs Stage::Dynamics
  /// One per row; needs Stage::Dynamics.
  std::function<std::vector<double>(const SimTK::State&)> gains;
};

/// A system's right-hand side evaluated without realizing it (the arm's:
/// arm/arm_dynamics.h), which the project's explicit method
/// (IntegratorKind::kDormandPrince) steps with instead of realizing the
/// system at every stage. It must give the derivatives a realization to
/// Acceleration gives. The run's State still holds t, y and the discrete
/// state, and is realized only for outputs that need it.
struct DirectRightHandSide {
  /// Reads from the state what stays fixed over a step (the clock's piece,
  /// locks, histories): at the start, after each accepted step, at restarts.
  std::function<void(const SimTK::State&)> prepare;
  /// ydot = f(t, y) (y and ydot of the state's size); false where the model
  /// cannot be evaluated (the step is retried smaller).
  std::function<bool(double t, const double* y, double* ydot)> derivative;
  /// Records the accepted step's end (t, y), which the state holds, in the
  /// state's discrete variables: the delay lines' samples, as a
  /// realization's auto-update would; with the step's continuous extension
  /// term (ode/ode_method.h) where the method has one, else nullptr.
  /// Returns the evaluations of f it made (0 if it kept the last one of
  /// derivative(), made at that point).
  std::function<long(SimTK::State&, double t, const double* y, const double* extension)>
      accept;
};

struct RunHooks {
  /// May change the state at each breakpoint (after the clock moved); returns
  /// the lowest stage it changed.
  std::function<SimTK::Stage(SimTK::State&, double t)> on_breakpoint;
  /// Copies discrete state (controller histories) from the integrator's state
  /// into the scratch state before an interpolated output.
  std::function<void(const SimTK::State& from, SimTK::State& to)> sync_scratch;
  /// The stage interpolated output states are realized to: Dynamics for
  /// callbacks that read forces or muscle outputs; Velocity (or lower) for
  /// those that read only q and u, which spares a realization per output.
  SimTK::Stage output_stage{SimTK::Stage::Dynamics};
  /// If set, every output is handed over as its time and the components
  /// state_output_indices of the state vector y (all of y if empty), in that
  /// order, instead: between steps the cubic Hermite interpolant of the
  /// step's ends (the same numbers an interpolated output state holds),
  /// nothing is realized for it, and the OutputCallback is not called:
  /// outputs of states only (angle, speed, fibre lengths, activations) at
  /// the price of interpolating the components asked for.
  std::function<void(double t, const std::vector<double>& values)> state_output;
  std::vector<int> state_output_indices;
  /// How the Rosenbrock-W method's matrix is estimated; empty: each column
  /// of y alone, all rows (n evaluations). Ignored by Simbody's integrators.
  std::vector<JacobianGroup> jacobian_groups;
  std::vector<JacobianTension> jacobian_tensions;
  /// If set (all three functions), dormand_prince steps with it; else it
  /// realizes the system like the Rosenbrock-W method.
  DirectRightHandSide direct;
  /// Numbers each output row holds (0: one), for the bound on output size.
  long output_values{0};
};

/// The most numbers a run's outputs may hold (rows times values per row): 1e8,
/// about 0.8 GB as doubles or 1.7 GB as CSV. A grid that needs more is an
/// InputError before the run starts.
constexpr double kMaxOutputValues = 1e8;

SimulationStats runSimulation(const SimTK::MultibodySystem& system,
                              const SimTK::State& initial, const ScheduleClock& clock,
                              const IntegratorSettings& settings, double end_time_s,
                              double dt_out_s, const OutputCallback& out,
                              const RunHooks& hooks = {});

}  // namespace ehtm
