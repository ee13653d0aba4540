#include "arm/arm_figure.h"

#include <Eigen/Geometry>

#include <algorithm>

#include "arm/cylinder_wrap.h"

namespace ehtm {

namespace {

Eigen::Vector3d eigen(const Vec3d& v) {
  return {v[0], v[1], v[2]};
}

/// The farthest a path point on `body` is from the elbow centre [m].
double reach(const ArmModel& model, ArmBody body, const Eigen::Vector3d& elbow) {
  double r = 0.0;
  for (const ArmMuscle& m : model.muscles) {
    for (const PathPoint& p : m.path) {
      if (p.body == body) r = std::max(r, (eigen(p.p_m) - elbow).norm());
    }
  }
  return r;
}

}  // namespace

ArmFigure armFigure(const ArmModel& model, double angle_rad, int arc_points) {
  const Eigen::Vector3d elbow = eigen(model.elbow.location_m);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(angle_rad, eigen(model.elbow.axis).normalized())
          .toRotationMatrix();
  const auto place = [&](const PathPoint& p) -> Eigen::Vector3d {
    return p.body == ArmBody::kForearm
               ? Eigen::Vector3d(elbow + R * (eigen(p.p_m) - elbow))
               : eigen(p.p_m);
  };
  ArmFigure f;
  const Eigen::Vector3d g = eigen(model.gravity_m_s2);
  const Eigen::Vector3d up =
      g.norm() > 0 ? Eigen::Vector3d(-g.normalized()) : Eigen::Vector3d::UnitY();
  f.bodies.push_back(
      {"upper_arm", {elbow + reach(model, ArmBody::kUpperArm, elbow) * up, elbow}});
  const Eigen::Vector3d com = eigen(model.forearm.com_m) - elbow;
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
            WrapCylinder{eigen(c.center_m), eigen(c.axis), c.radius_m, c.sense},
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
