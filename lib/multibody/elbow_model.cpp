#include "multibody/elbow_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ehtm {

namespace {

inline constexpr const char* kForearm = "forearm";

// Body-fixed X-Y-Z angles of a rotation that takes z onto the unit vector a:
// R_x(alpha) R_y(beta) z = (sin beta, -sin alpha cos beta, cos alpha cos beta).
Vec3 zOnto(const Vec3d& axis) {
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n;
  return {std::atan2(-y, z), std::asin(std::clamp(x, -1.0, 1.0)), 0.0};
}

}  // namespace

MultibodyModel multibodyModel(const ArmModel& arm) {
  MultibodyModel m;
  m.name = arm.name;
  m.source = arm.source;
  m.gravity_m_s2 = arm.gravity_m_s2;

  const ForearmSegment& f = arm.forearm;
  const auto& I = f.inertia_about_com_kg_m2;
  m.bodies.push_back({kForearm,
                      f.mass_kg,
                      f.com_m,
                      {I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]}});

  const ElbowJoint& e = arm.elbow;
  Coordinate q;
  q.name = kElbowCoordinate;
  q.range_min = e.range_min_rad;
  q.range_max = e.range_max_rad;
  q.clamped = true;
  q.stop_stiffness = e.limit_stiffness_N_m_per_rad;
  q.stop_dissipation = e.limit_dissipation_s_per_rad;
  q.damping = e.damping_N_m_s_per_rad;
  m.coordinates.push_back(q);

  // Parent and child frames coincide at q = 0: the forearm's frame is then
  // the upper arm's, in which the format gives its points.
  const BodyFrame at_elbow{kGroundBody, e.location_m, zOnto(e.axis)};
  Joint pin;
  pin.name = "elbow";
  pin.kind = JointKind::kPin;
  pin.parent = at_elbow;
  pin.child = at_elbow;
  pin.child.body = kForearm;
  pin.coordinates = {0};
  m.joints.push_back(pin);

  for (const ArmMuscle& a : arm.muscles) {
    ModelMuscle muscle;
    muscle.name = a.id;
    muscle.type = a.type;
    muscle.F_max_N = a.params.F_max;
    muscle.l_CEopt_m = a.params.l_CEopt;
    muscle.l_SEE0_m = a.params.l_SEE0;
    muscle.source.class_name = "ehtm-arm elbow format";
    muscle.path_length_offset_m = a.path_length_offset_m;
    for (const PathPoint& p : a.path) {
      ModelPathPoint point;
      point.name = p.name;
      point.body = p.body == ArmBody::kForearm ? kForearm : kGroundBody;
      point.location_m = p.p_m;
      muscle.points.push_back(point);
    }
    if (a.wrap_cylinder) {
      const CylinderSpec& c = *a.wrap_cylinder;
      WrapObject o;
      o.name = a.id + "_cylinder";
      o.kind = WrapKind::kCylinder;
      o.frame = {kGroundBody, c.center_m, zOnto(c.axis)};
      o.radius_m = c.radius_m;
      o.length_m = std::numeric_limits<double>::infinity();
      o.sense = c.sense;
      const int index = static_cast<int>(m.wrap_objects.size());
      m.wrap_objects.push_back(o);
      for (std::size_t k = 0; k + 1 < a.path.size(); ++k) {
        if (a.path[k].body == a.path[k + 1].body) continue;
        // OpenSim's 1-based range: the two points of the crossing segment.
        muscle.wraps.push_back({index, static_cast<int>(k) + 1, static_cast<int>(k) + 2});
      }
    }
    m.muscles.push_back(muscle);
  }
  return m;
}

std::vector<MuscleParameters> muscleParameters(const ArmModel& arm) {
  std::vector<MuscleParameters> out;
  for (const ArmMuscle& m : arm.muscles) out.push_back(m.params);
  return out;
}

}  // namespace ehtm
