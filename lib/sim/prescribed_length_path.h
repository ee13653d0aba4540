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

  PathKinematics kinematics(const SimTK::State& s) const override {
    const double t_active = clock_.activeTime(s);
    return {length_.valueOnPiece(t_active, s.getTime()),
            length_.slopeOnPiece(t_active, s.getTime())};
  }
  double length(const SimTK::State& s) const override {
    return length_.valueOnPiece(clock_.activeTime(s), s.getTime());
  }
  void applyTension(const SimTK::State&, double,
                    SimTK::Vector_<SimTK::SpatialVec>&) const override {}

 private:
  PiecewiseLinear length_;
  const ScheduleClock& clock_;
};

}  // namespace ehtm
