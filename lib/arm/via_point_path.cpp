#include "arm/via_point_path.h"

#include "arm/vec3.h"

namespace ehtm {

namespace {
const SimTK::Transform X_GG;  // Ground's transform in Ground: the identity
}  // namespace

ViaPointPath::ViaPointPath(const SimTK::MobilizedBody& upper_arm,
                           const SimTK::MobilizedBody& forearm, ElbowRoute route)
    : upper_arm_(&upper_arm),
      forearm_(&forearm),
      forearm_index_(forearm.getMobilizedBodyIndex()),
      route_(std::move(route)) {
  for (const ElbowCrossing& c : route_.crossings) {
    p_from_.push_back(toSimTK(c.from));
    p_to_.push_back(toSimTK(c.to));
  }
  // Each crossing applies at most two body forces; PathGeometry holds a fixed
  // number (no allocation per realization); ElbowRoute admits at most
  // kMaxElbowCrossings.
  static_assert(2 * kMaxElbowCrossings <= PathGeometry::kMaxForces);
}

PathGeometry ViaPointPath::geometry(const SimTK::State& s) const {
  PathGeometry g;
  g.length = route_.constant_length_m;
  const SimTK::Transform& X_GF = forearm_->getBodyTransform(s);
  for (std::size_t k = 0; k < route_.crossings.size(); ++k) {
    const ElbowCrossing& c = route_.crossings[k];
    const SimTK::Transform& X_GA = c.from_forearm ? X_GF : X_GG;
    const SimTK::Transform& X_GB = c.to_forearm ? X_GF : X_GG;
    const SimTK::Vec3 r_A = X_GA.R() * p_from_[k], r_B = X_GB.R() * p_to_[k];
    const SimTK::Vec3 a = X_GA.p() + r_A, b = X_GB.p() + r_B;
    const WrappedSegment w = route_.segment(c, toEigen(a), toEigen(b));
    g.length += w.length_m;
    const SimTK::Vec3 u_start = toSimTK(w.u_start), u_end = toSimTK(w.u_end);
    // The tension pulls the proximal end along u_start and the distal end back along
    // u_end.
    if (c.from_forearm) g.addForce(forearm_index_, r_A, u_start);
    if (c.to_forearm) g.addForce(forearm_index_, r_B, -u_end);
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
