#include "arm/via_point_path.h"

#include "arm/vec3.h"
#include "common/input_error.h"

namespace ehtm {

namespace {
const SimTK::Transform X_GG;  // Ground's transform in Ground: the identity
}  // namespace

ViaPointPath::ViaPointPath(const SimTK::MobilizedBody& upper_arm,
                           const SimTK::MobilizedBody& forearm,
                           const std::vector<PathPoint>& points, double offset_m,
                           const std::optional<CylinderSpec>& wrap)
    : upper_arm_(&upper_arm),
      forearm_(&forearm),
      forearm_index_(forearm.getMobilizedBodyIndex()),
      constant_length_m_(offset_m) {
  if (wrap) {
    wrap_ = WrapCylinder{toEigen(wrap->center_m), toEigen(wrap->axis), wrap->radius_m,
                         wrap->sense};
  }
  const auto body = [&](ArmBody b) {
    return b == ArmBody::kUpperArm ? &upper_arm : &forearm;
  };
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const PathPoint& a = points[i];
    const PathPoint& b = points[i + 1];
    if (a.body == b.body) {
      constant_length_m_ += (toSimTK(b.p_m) - toSimTK(a.p_m)).norm();
    } else {
      CrossingSegment c{
          body(a.body),   toSimTK(a.p_m),           body(b.body),
          toSimTK(b.p_m), body(a.body)->isGround(), body(b.body)->isGround(),
          std::nullopt};
      // A start on Ground is where it is at every evaluation: its part of
      // the wrap is prepared once.
      if (wrap_ && c.from_ground) c.fixed_from = preparedWrapEnd(*wrap_, toEigen(a.p_m));
      crossings_.push_back(c);
    }
  }
  // Each crossing applies at most two body forces; PathGeometry holds a fixed
  // number (no allocation per realization). The model reader admits at most
  // kMaxElbowCrossings; a path built in code is checked here.
  static_assert(2 * kMaxElbowCrossings <= PathGeometry::kMaxForces);
  if (crossings_.size() > static_cast<std::size_t>(kMaxElbowCrossings)) {
    throw InputError("muscle path: " + std::to_string(crossings_.size()) +
                     " elbow crossings, at most " + std::to_string(kMaxElbowCrossings));
  }
}

PathGeometry ViaPointPath::geometry(const SimTK::State& s) const {
  PathGeometry g;
  g.length = constant_length_m_;
  for (const CrossingSegment& c : crossings_) {
    const SimTK::Transform& X_GA = c.from_ground ? X_GG : c.from->getBodyTransform(s);
    const SimTK::Transform& X_GB = c.to_ground ? X_GG : c.to->getBodyTransform(s);
    const SimTK::Vec3 r_A = X_GA.R() * c.p_from, r_B = X_GB.R() * c.p_to;
    const SimTK::Vec3 a = X_GA.p() + r_A, b = X_GB.p() + r_B;
    const WrappedSegment w = crossingSegment(
        wrap_, c.fixed_from ? &*c.fixed_from : nullptr, toEigen(a), toEigen(b));
    g.length += w.length_m;
    const SimTK::Vec3 u_start = toSimTK(w.u_start), u_end = toSimTK(w.u_end);
    // The tension pulls the proximal end along u_start and the distal end back along
    // u_end.
    if (!c.from_ground) g.addForce(c.from->getMobilizedBodyIndex(), r_A, u_start);
    if (!c.to_ground) g.addForce(c.to->getMobilizedBodyIndex(), r_B, -u_end);
  }
  return g;
}

double ViaPointPath::speed(const SimTK::State& s, const PathGeometry& g) const {
  // d l / dt = sum over the path's ends of (unit force) . (station velocity) with
  // a minus sign: each unit force points along the path away from its end.
  double v = 0.0;
  for (int i = 0; i < g.n_forces; ++i) {
    const SimTK::MobilizedBody& body =
        g.body[i] == forearm_index_ ? *forearm_ : *upper_arm_;
    const SimTK::SpatialVec& V_GB = body.getBodyVelocity(s);
    const SimTK::Vec3 v_station = V_GB[1] + V_GB[0] % g.r_G[i];
    v -= SimTK::dot(g.unit_force[i], v_station);
  }
  return v;
}

}  // namespace ehtm
