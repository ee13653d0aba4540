#pragma once
// A muscle's geometry path on a SimbodyModel: its points in order, each fixed
// on a body (a conditional point only while its coordinate is inside its
// range; a moving point where its functions of the coordinates put it),
// joined by straight segments. The length is the segments' sum; a tension T
// pulls each point along its segments, F_k = T (u_k - u_{k-1}) with u_k the
// unit vector from point k to k + 1, applied to its body, and a moving point
// adds F_k . d(location)/dq to the generalized force of each coordinate it
// follows (its virtual work). The lengthening speed is the points' relative
// velocity along the segments. As a MusclePath it drives a MuscleForce
// (sim/muscle_force.h) on the model's system. Wrap objects are not applied
// yet (the path runs straight where OpenSim would wrap it).

#include <Simbody.h>

#include <vector>

#include "multibody/simbody_model.h"
#include "sim/muscle_path.h"

namespace ehtm {

class ModelPath final : public MusclePath {
 public:
  /// InputError naming the muscle if its path has more points or moving
  /// coordinates than a PathGeometry holds.
  ModelPath(const SimbodyModel& model, int muscle);

  /// Length and the forces per newton of tension, at Stage::Position.
  PathGeometry geometry(const SimTK::State& s) const override;
  /// [m/s], at Stage::Velocity.
  double speed(const SimTK::State& s, const PathGeometry&) const override {
    return lengtheningSpeed(s);
  }
  double lengtheningSpeed(const SimTK::State& s) const;
  /// Adds the forces of tension T [N] (>= 0 pulls) at Stage::Position.
  void applyTension(const SimTK::State& s, double tension,
                    SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                    SimTK::Vector& mobility_forces) const {
    geometry(s).applyTension(tension, body_forces, mobility_forces);
  }

 private:
  struct Point {
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 station;  ///< in the body's frame
    const ModelPathPoint* source;
  };
  /// The active points at s, with their stations where they move.
  std::vector<Point> activePoints(const SimTK::State& s) const;
  SimTK::Vec3 inGround(const SimTK::State& s, const Point& p) const;

  const SimbodyModel& model_;
  const ModelMuscle& muscle_;
  std::vector<SimTK::MobilizedBodyIndex> bodies_;  ///< per path point
};

}  // namespace ehtm
