#pragma once
// Where a muscle's stimulation STIM comes from. The muscle asks its source at
// every evaluation and hands it the muscle's own signals, so that a controller
// living inside the muscle (lambda, reflex) can use them; an open-loop
// schedule ignores them.

#include <Simbody.h>

#include "common/piecewise_linear.h"
#include "sim/schedule_clock.h"

namespace ehtm {

/// The muscle's own signals at the current instant.
struct MuscleSignals {
  double l_CE;  ///< fibre length [m]
  double l_CEopt;
};

class StimulationSource {
 public:
  virtual ~StimulationSource() = default;
  /// STIM in [0, 1].
  virtual double stimulation(const SimTK::State& s, const MuscleSignals& own) const = 0;
};

/// Open loop: a piecewise-linear STIM(t) with values in [0, 1].
class ScheduledStimulation : public StimulationSource {
 public:
  /// InputError (naming `context`) if a value is outside [0, 1].
  ScheduledStimulation(PiecewiseLinear stim, ScheduleClock& clock, const std::string& context);
  double stimulation(const SimTK::State& s, const MuscleSignals&) const override {
    return stim_.valueOnPiece(clock_.activeTime(s), s.getTime());
  }
  const PiecewiseLinear& curve() const { return stim_; }

 private:
  PiecewiseLinear stim_;
  const ScheduleClock& clock_;
};

}  // namespace ehtm
