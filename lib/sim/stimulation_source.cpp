#include "sim/stimulation_source.h"

#include "common/input_error.h"

namespace ehtm {

ScheduledStimulation::ScheduledStimulation(PiecewiseLinear stim, ScheduleClock& clock,
                                           const std::string& context)
    : stim_(std::move(stim)), clock_(clock) {
  for (const auto& p : stim_.points()) {
    if (!(p.value >= 0.0 && p.value <= 1.0)) {
      throw InputError(context + ": stimulation " + formatNumber(p.value) + " at t = " +
                       formatNumber(p.t) + " s is outside the allowed range [0, 1]");
    }
  }
  clock.addBreakpoints(stim_.breakpoints());
}

}  // namespace ehtm
