#include "arm/via_point_path.h"

namespace ehtm {

ViaPointPath::ViaPointPath(const SimTK::MobilizedBody& upper_arm,
                           const SimTK::MobilizedBody& forearm,
                           const std::vector<PathPoint>& points, double offset_m,
                           const std::optional<CylinderSpec>& wrap)
    : constant_length_m_(offset_m) {
  if (wrap) {
    const auto e = [](const Vec3d& v) { return Eigen::Vector3d(v[0], v[1], v[2]); };
    const WrapSense sense = wrap->sense == "positive"   ? WrapSense::kPositive
                            : wrap->sense == "negative" ? WrapSense::kNegative
                                                        : WrapSense::kShorter;
    wrap_ = WrapCylinder{e(wrap->center_m), e(wrap->axis), wrap->radius_m, sense};
  }
  const auto body = [&](ArmBody b) { return b == ArmBody::kUpperArm ? &upper_arm : &forearm; };
  const auto vec = [](const Vec3d& p) { return SimTK::Vec3(p[0], p[1], p[2]); };
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const PathPoint& a = points[i];
    const PathPoint& b = points[i + 1];
    if (a.body == b.body) {
      constant_length_m_ += (vec(b.p_m) - vec(a.p_m)).norm();
    } else {
      crossings_.push_back({body(a.body), vec(a.p_m), body(b.body), vec(b.p_m)});
    }
  }
}

ViaPointPath::SegmentGeometry ViaPointPath::geometry(const SimTK::State& s,
                                                    const CrossingSegment& c) const {
  const SimTK::Vec3 a = c.from->findStationLocationInGround(s, c.p_from);
  const SimTK::Vec3 b = c.to->findStationLocationInGround(s, c.p_to);
  if (!wrap_) {
    const SimTK::Vec3 d = b - a;
    const double len = d.norm();
    return {len, d / len, d / len};
  }
  const WrappedSegment w =
      wrapSegment(*wrap_, Eigen::Vector3d(a[0], a[1], a[2]), Eigen::Vector3d(b[0], b[1], b[2]));
  return {w.length_m, SimTK::Vec3(w.u_start[0], w.u_start[1], w.u_start[2]),
          SimTK::Vec3(w.u_end[0], w.u_end[1], w.u_end[2])};
}

double ViaPointPath::length(const SimTK::State& s) const {
  double l = constant_length_m_;
  for (const CrossingSegment& c : crossings_) l += geometry(s, c).length;
  return l;
}

PathKinematics ViaPointPath::kinematics(const SimTK::State& s) const {
  PathKinematics k{constant_length_m_, 0.0};
  for (const CrossingSegment& c : crossings_) {
    const SegmentGeometry g = geometry(s, c);
    k.length += g.length;
    k.speed += SimTK::dot(g.u_end, c.to->findStationVelocityInGround(s, c.p_to)) -
               SimTK::dot(g.u_start, c.from->findStationVelocityInGround(s, c.p_from));
  }
  return k;
}

void ViaPointPath::applyTension(const SimTK::State& s, double tension,
                                SimTK::Vector_<SimTK::SpatialVec>& body_forces) const {
  for (const CrossingSegment& c : crossings_) {
    const SegmentGeometry g = geometry(s, c);
    c.from->applyForceToBodyPoint(s, c.p_from, tension * g.u_start, body_forces);
    c.to->applyForceToBodyPoint(s, c.p_to, -tension * g.u_end, body_forces);
  }
}

}  // namespace ehtm
