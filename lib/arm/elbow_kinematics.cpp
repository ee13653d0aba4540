#include "arm/elbow_kinematics.h"

#include <Eigen/Geometry>

#include <string>
#include <utility>

#include "arm/eigen_vec3.h"
#include "common/input_error.h"

namespace ehtm {

ElbowRoute::ElbowRoute(const ArmMuscle& muscle)
    : constant_length_m(muscle.path_length_offset_m) {
  if (muscle.wrap_cylinder) {
    const CylinderSpec& c = *muscle.wrap_cylinder;
    wrap = WrapCylinder{toEigen(c.center_m), toEigen(c.axis), c.radius_m, c.sense};
  }
  for (std::size_t k = 0; k + 1 < muscle.path.size(); ++k) {
    const PathPoint& a = muscle.path[k];
    const PathPoint& b = muscle.path[k + 1];
    if (a.body == b.body) {
      constant_length_m += (toEigen(b.p_m) - toEigen(a.p_m)).norm();
      continue;
    }
    ElbowCrossing c{toEigen(a.p_m), toEigen(b.p_m), a.body == ArmBody::kForearm,
                    b.body == ArmBody::kForearm, std::nullopt};
    // A start on the upper arm is where it is at every angle.
    if (wrap && !c.from_forearm) c.fixed_from = preparedWrapEnd(*wrap, c.from);
    crossings.push_back(c);
  }
  if (crossings.size() > static_cast<std::size_t>(kMaxElbowCrossings)) {
    throw InputError("muscle " + muscle.id + ": its path crosses the elbow " +
                     std::to_string(crossings.size()) + " times, at most " +
                     std::to_string(kMaxElbowCrossings));
  }
}

namespace {

bool sameCylinder(const std::optional<WrapCylinder>& a, const std::optional<WrapCylinder>& b) {
  if (!a || !b) return !a && !b;
  return a->center_m == b->center_m && a->axis == b->axis && a->radius_m == b->radius_m &&
         a->sense == b->sense;
}

// Two crossings that give the same numbers at every angle.
bool sameCrossing(const ElbowRoute& ra, const ElbowCrossing& a, const ElbowRoute& rb,
                  const ElbowCrossing& b) {
  return a.from == b.from && a.to == b.to && a.from_forearm == b.from_forearm &&
         a.to_forearm == b.to_forearm && sameCylinder(ra.wrap, rb.wrap);
}

}  // namespace

ElbowKinematics::ElbowKinematics(const ArmModel& model)
    : axis_(toEigen(model.elbow.axis).normalized()),
      elbow_m_(toEigen(model.elbow.location_m)),
      com_m_(toEigen(model.forearm.com_m)),
      weight_N_(model.forearm.mass_kg * toEigen(model.gravity_m_s2)) {
  const ForearmSegment& f = model.forearm;
  Eigen::Matrix3d I_com;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) I_com(r, c) = f.inertia_about_com_kg_m2[r][c];
  }
  inertia_kg_m2_ =
      axis_.dot(I_com * axis_) + f.mass_kg * axis_.cross(com_m_ - elbow_m_).squaredNorm();
  for (const ArmMuscle& m : model.muscles) routes_.emplace_back(m);
  for (std::size_t r = 0; r < routes_.size(); ++r) {
    std::vector<int>& of = distinct_of_.emplace_back();
    for (std::size_t c = 0; c < routes_[r].crossings.size(); ++c) {
      std::size_t k = 0;
      while (k < distinct_.size() &&
             !sameCrossing(routes_[r], routes_[r].crossings[c], routes_[distinct_[k].first],
                           routes_[distinct_[k].first].crossings[distinct_[k].second]))
        ++k;
      if (k == distinct_.size()) distinct_.emplace_back(r, c);
      of.push_back(static_cast<int>(k));
    }
  }
}

Eigen::Matrix3d ElbowKinematics::rotation(double q_rad) const {
  return Eigen::AngleAxisd(q_rad, axis_).toRotationMatrix();
}

PathKinematics ElbowKinematics::crossing(const ElbowRoute& route, const ElbowCrossing& c,
                                         const Eigen::Matrix3d& R) const {
  const Eigen::Vector3d a = c.from_forearm ? place(c.from, R) : c.from,
                        b = c.to_forearm ? place(c.to, R) : c.to;
  const WrappedSegment w = route.segment(c, a, b);
  // The tension pulls the proximal end along u_start and the distal end back
  // along u_end; its torque about the axis per newton. A crossing has one
  // end on the forearm.
  const double r = c.from_forearm ? axis_.dot((a - elbow_m_).cross(w.u_start))
                                  : -axis_.dot((b - elbow_m_).cross(w.u_end));
  return {w.length_m, r};
}

PathKinematics ElbowKinematics::path(int i, const Eigen::Matrix3d& R) const {
  const ElbowRoute& route = routes_[i];
  PathKinematics k{route.constant_length_m, 0.0};
  for (const ElbowCrossing& c : route.crossings) {
    const PathKinematics part = crossing(route, c, R);
    k.length_m += part.length_m;
    k.moment_arm_m += part.moment_arm_m;
  }
  return k;
}

void ElbowKinematics::paths(const Eigen::Matrix3d& R, PathKinematics* out) const {
  thread_local std::vector<PathKinematics> parts;
  parts.resize(distinct_.size());
  for (std::size_t d = 0; d < distinct_.size(); ++d) {
    const ElbowRoute& route = routes_[distinct_[d].first];
    parts[d] = crossing(route, route.crossings[distinct_[d].second], R);
  }
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    PathKinematics k{routes_[i].constant_length_m, 0.0};
    for (int d : distinct_of_[i]) {
      k.length_m += parts[static_cast<std::size_t>(d)].length_m;
      k.moment_arm_m += parts[static_cast<std::size_t>(d)].moment_arm_m;
    }
    out[i] = k;
  }
}

double ElbowKinematics::gravityTorque(const Eigen::Matrix3d& R) const {
  return axis_.dot((R * (com_m_ - elbow_m_)).cross(weight_N_));
}

double ElbowKinematics::forceTorque(const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& force,
                                    const Eigen::Matrix3d& R) const {
  return axis_.dot((R * (p - elbow_m_)).cross(force));
}

}  // namespace ehtm
