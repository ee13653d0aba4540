#include "arm/via_point_path.h"

namespace ehtm {

ViaPointPath::ViaPointPath(const SimTK::MobilizedBody& upper_arm,
                           const SimTK::MobilizedBody& forearm,
                           const std::vector<PathPoint>& points, double offset_m)
    : constant_length_m_(offset_m) {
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

double ViaPointPath::length(const SimTK::State& s) const {
  double l = constant_length_m_;
  for (const CrossingSegment& c : crossings_) {
    l += (c.to->findStationLocationInGround(s, c.p_to) -
          c.from->findStationLocationInGround(s, c.p_from))
             .norm();
  }
  return l;
}

PathKinematics ViaPointPath::kinematics(const SimTK::State& s) const {
  PathKinematics k{constant_length_m_, 0.0};
  for (const CrossingSegment& c : crossings_) {
    const SimTK::Vec3 d = c.to->findStationLocationInGround(s, c.p_to) -
                          c.from->findStationLocationInGround(s, c.p_from);
    const double len = d.norm();
    const SimTK::Vec3 v = c.to->findStationVelocityInGround(s, c.p_to) -
                          c.from->findStationVelocityInGround(s, c.p_from);
    k.length += len;
    k.speed += SimTK::dot(d, v) / len;
  }
  return k;
}

void ViaPointPath::applyTension(const SimTK::State& s, double tension,
                                SimTK::Vector_<SimTK::SpatialVec>& body_forces) const {
  for (const CrossingSegment& c : crossings_) {
    const SimTK::Vec3 d = c.to->findStationLocationInGround(s, c.p_to) -
                          c.from->findStationLocationInGround(s, c.p_from);
    const SimTK::Vec3 f = tension * d / d.norm();
    c.from->applyForceToBodyPoint(s, c.p_from, f, body_forces);
    c.to->applyForceToBodyPoint(s, c.p_to, -f, body_forces);
  }
}

}  // namespace ehtm
