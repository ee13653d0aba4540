#include "arm/arm_figure.h"

#include <Eigen/Geometry>

#include <algorithm>

#include "arm/cylinder_wrap.h"
#include "arm/eigen_vec3.h"

namespace ehtm {

namespace {

/// The farthest a path point on `body` is from the elbow centre [m].
double reach(const ArmModel& model, ArmBody body, const Eigen::Vector3d& elbow) {
  double r = 0.0;
  for (const ArmMuscle& m : model.muscles) {
    for (const PathPoint& p : m.path) {
      if (p.body == body) r = std::max(r, (toEigen(p.p_m) - elbow).norm());
    }
  }
  return r;
}

}  // namespace

ArmFigure armFigure(const ArmModel& model, double angle_rad, int arc_points) {
  const Eigen::Vector3d elbow = toEigen(model.elbow.location_m);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(angle_rad, toEigen(model.elbow.axis).normalized())
          .toRotationMatrix();
  const auto place = [&](const PathPoint& p) -> Eigen::Vector3d {
    return p.body == ArmBody::kForearm
               ? Eigen::Vector3d(elbow + R * (toEigen(p.p_m) - elbow))
               : toEigen(p.p_m);
  };
  ArmFigure f;
  const Eigen::Vector3d g = toEigen(model.gravity_m_s2);
  const Eigen::Vector3d up =
      g.norm() > 0 ? Eigen::Vector3d(-g.normalized()) : Eigen::Vector3d::UnitY();
  f.bodies.push_back(
      {"upper_arm", {elbow + reach(model, ArmBody::kUpperArm, elbow) * up, elbow}});
  const Eigen::Vector3d com = toEigen(model.forearm.com_m) - elbow;
  const Eigen::Vector3d along =
      com.norm() > 0 ? Eigen::Vector3d(com.normalized()) : Eigen::Vector3d(-up);
  f.bodies.push_back(
      {"forearm", {elbow, elbow + reach(model, ArmBody::kForearm, elbow) * (R * along)}});

  for (const ArmMuscle& m : model.muscles) {
    FigureLine line{m.id, {}};
    for (std::size_t k = 0; k < m.path.size(); ++k) {
      const Eigen::Vector3d p = place(m.path[k]);
      if (k > 0 && m.wrap_cylinder && m.path[k].body != m.path[k - 1].body) {
        const CylinderSpec& c = *m.wrap_cylinder;
        const std::vector<Eigen::Vector3d> wrapped = wrapPolyline(
            WrapCylinder{toEigen(c.center_m), toEigen(c.axis), c.radius_m, c.sense},
            line.points.back(), p, arc_points);
        line.points.insert(line.points.end(), wrapped.begin() + 1, wrapped.end() - 1);
      }
      line.points.push_back(p);
    }
    f.muscles.push_back(std::move(line));
  }
  return f;
}

}  // namespace ehtm
