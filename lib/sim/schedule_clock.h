#pragma once
// The simulation's clock for time schedules, and the keeper of the step
// limit that elements with delayed signals need (piecewise-linear curves): a
// discrete variable t_active, the last breakpoint passed. Curves are evaluated
// on the piece in force at t_active (PiecewiseLinear::valueOnPiece), so the
// integrator never straddles a kink or a step: runSimulation ends a step at
// each breakpoint (a scheduled event time for the integrator), moves
// t_active there, and the next step starts on the new piece.

#include <Simbody.h>

#include <vector>

namespace ehtm {

class ScheduleClock {
 public:
  /// Adds the clock's state variable to `forces`. Breakpoints may be added
  /// until the system's topology is realized.
  explicit ScheduleClock(SimTK::GeneralForceSubsystem& forces);

  void addBreakpoints(const std::vector<double>& times);

  /// Limits every run's integrator step to at most this [s] (the delay
  /// line's contract, kMaxStepPerDelay: elements that read delayed signals
  /// register it when they are added). The smallest limit wins.
  void limitStep(double max_step_s);
  /// The step limit [s]; 0: none.
  double maxStep() const;
  /// Whether an element reads a delayed signal (it registered limitStep):
  /// such a run's default accuracy is the tighter one
  /// (IntegratorSettings::accuracyFor).
  bool delayedFeedback() const { return maxStep() > 0; }

  /// The breakpoint time that the curves are currently evaluated after.
  double activeTime(const SimTK::State& s) const;
  /// Sets t_active; call with the start time before a run.
  void setActiveTime(SimTK::State& s, double t) const;
  /// The first breakpoint after t (at or after t if include_t); Infinity if none.
  double nextBreakpoint(double t, bool include_t) const;

  class Impl;

 private:
  Impl* impl_;  // owned by the system (a Force::Custom implementation)
};

}  // namespace ehtm
