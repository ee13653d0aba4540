#pragma once
// Where a muscle-tendon unit runs: its length l_MTU, lengthening speed v_MTU,
// and how its tension T acts on the bodies. Implementations: a prescribed
// length over time (single-muscle experiments) and a via-point path on bodies.

#include <Simbody.h>

namespace ehtm {

struct PathKinematics {
  double length;  ///< l_MTU [m]
  double speed;   ///< v_MTU = d l_MTU / dt [m/s]
};

class MusclePath {
 public:
  virtual ~MusclePath() = default;
  /// Needs the matter subsystem realized to Stage::Velocity.
  virtual PathKinematics kinematics(const SimTK::State& s) const = 0;
  /// Length alone; needs Stage::Position.
  virtual double length(const SimTK::State& s) const = 0;
  /// Adds the body forces of a tension T >= 0 pulling the path's ends together.
  virtual void applyTension(const SimTK::State& s, double tension,
                            SimTK::Vector_<SimTK::SpatialVec>& body_forces) const = 0;
};

}  // namespace ehtm
