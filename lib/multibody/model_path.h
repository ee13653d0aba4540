#pragma once
// A muscle's geometry path on a SimbodyModel: its points in order, each fixed
// on a body (a conditional point only while its coordinate is inside its
// range; a moving point where its functions of the coordinates put it),
// joined by straight segments, and wrapped over the muscle's wrap objects
// (model/wrap_surface.h) the way OpenSim does: each wrap object, in order,
// takes the segment within its range of points that it lengthens least, and
// puts its two tangent points into the path; with several objects the
// passes repeat until the length settles (at most 8). The length is the sum
// of segments and arcs.
//
// A tension T pulls each point along its segments, F_k = T (u_k - u_{k-1})
// with u_k the unit vector from point k to k + 1 (an arc pulls nothing at
// its ends: the wrap object takes the tension at its tangent points). On a
// wrap that is not a geodesic (an ellipsoid cut off its principal planes)
// the forces come from the gradient of the wrapped length instead, so that
// they stay the length's virtual work. A moving point adds F_k .
// d(location)/dq to the generalized force of each coordinate it follows.
// The lengthening speed is the power of those unit forces, -sum F . v, so
// that speed, forces and -dl/dq agree by construction. As a MusclePath it
// drives a MuscleForce (sim/muscle_force.h) on the model's system.

#include <Simbody.h>

#include <optional>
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
  double speed(const SimTK::State& s, const PathGeometry& g) const override;
  double lengtheningSpeed(const SimTK::State& s) const { return speed(s, geometry(s)); }
  /// The generalized forces of a unit tension along geometry g at s
  /// (sim/muscle_path.h), on this path's model.
  SimTK::Vector unitGeneralizedForces(const SimTK::State& s,
                                      const PathGeometry& g) const {
    return ehtm::unitGeneralizedForces(model_.matter(), s, g);
  }
  /// Adds the forces of tension T [N] (>= 0 pulls) at Stage::Position.
  void applyTension(const SimTK::State& s, double tension,
                    SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                    SimTK::Vector& mobility_forces) const {
    geometry(s).applyTension(tension, body_forces, mobility_forces);
  }

 private:
  struct Point {
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 station;           ///< in the body's frame
    const ModelPathPoint* source;  ///< null for a wrap's tangent point
    int index{-1};                 ///< in the muscle's points (-1: a tangent point)
    SimTK::Vec3 x;                 ///< in Ground
    int wrap{-1};         ///< a tangent point's wrap (index into the muscle's wraps)
    double arc_m{0};      ///< the first tangent point: the arc to the second
    bool geodesic{true};  ///< a tangent point: its wrap's SurfaceWrap::geodesic
  };
  struct Wrap {
    const WrapObject* object;
    SimTK::MobilizedBodyIndex body;
    SimTK::Transform X_BW;  ///< the wrap object's frame on its body
    int first{0}, last{0};  ///< the range of path points, 0-based
  };
  class Frames;  // the bodies' transforms at a state, each looked up once
  /// The active points at s, with their stations where they move.
  std::vector<Point> activePoints(const SimTK::State& s, Frames& X) const;
  /// Puts each wrap's tangent points into the path.
  void applyWraps(Frames& X, std::vector<Point>& path) const;
  /// Where wrap w would put its tangent points on the segment a -> b: the
  /// length it adds, or nothing if it does not wrap.
  std::optional<double> tryWrap(Frames& X, int w, const Point& a, const Point& b,
                                Point& t1, Point& t2) const;

  const SimbodyModel& model_;
  const ModelMuscle& muscle_;
  std::vector<SimTK::MobilizedBodyIndex> bodies_;  ///< per path point
  std::vector<Wrap> wraps_;
};

}  // namespace ehtm
