#pragma once
// A muscle path whose length is a given function of time (an MTU clamped in an
// ergometer): l_MTU(t) piecewise linear, v_MTU its slope. Applies no body force.

#include "common/piecewise_linear.h"
#include "sim/muscle_path.h"
#include "sim/schedule_clock.h"

namespace ehtm {

class PrescribedLengthPath : public MusclePath {
 public:
  /// Registers the curve's breakpoints with `clock`.
  PrescribedLengthPath(PiecewiseLinear length_m, ScheduleClock& clock)
      : length_(std::move(length_m)), clock_(clock) {
    clock.addBreakpoints(length_.breakpoints());
  }

  PathGeometry geometry(const SimTK::State& s) const override {
    PathGeometry g;
    g.length = length_.valueOnPiece(clock_.activeTime(s), s.getTime());
    return g;  // no body forces
  }
  double speed(const SimTK::State& s, const PathGeometry&) const override {
    return length_.slopeOnPiece(clock_.activeTime(s), s.getTime());
  }

 private:
  PiecewiseLinear length_;
  const ScheduleClock& clock_;
};

}  // namespace ehtm
