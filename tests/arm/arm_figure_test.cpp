// The arm's picture (arm/arm_figure.h) is the arm the dynamics moves: each
// drawn path plus its offset is the muscle's l_MTU at that angle, and the
// forearm's line turns by the elbow angle about the elbow's axis.

#include "arm/arm_figure.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "arm/arm_system.h"
#include "arm/eigen_vec3.h"
#include "arm_fixtures.h"
#include "common/units.h"

namespace ehtm {
namespace {

double polylineLength(const std::vector<Eigen::Vector3d>& points) {
  double sum = 0;
  for (std::size_t k = 1; k < points.size(); ++k)
    sum += (points[k] - points[k - 1]).norm();
  return sum;
}

ArmSetup defaultSetup(const ArmModel& m) {
  ArmSetup setup;
  setup.controllers.resize(m.muscles.size());
  return setup;
}

TEST(ArmFigure, DrawnPathsAreTheMusclesLengths) {
  for (const ArmModel& model : {test::femaleArm(), test::maleArm()}) {
    const ArmSystem arm(model, defaultSetup(model));
    for (double deg : {5.0, 45.0, 90.0, 120.0, 147.5}) {
      const ArmFigure f = armFigure(model, deg * kRadPerDeg, 64);
      ASSERT_EQ(f.muscles.size(), model.muscles.size());
      for (std::size_t i = 0; i < model.muscles.size(); ++i) {
        EXPECT_EQ(f.muscles[i].name, model.muscles[i].id);
        const double drawn =
            polylineLength(f.muscles[i].points) + model.muscles[i].path_length_offset_m;
        const double l_MTU =
            arm.dynamics().kinematics().path(static_cast<int>(i), deg * kRadPerDeg).length_m;
        // 63 chords on at most half a turn of a cylinder of at most 20 mm
        // fall short of the arc by under R theta^3 / (24 n^2) = 7e-6 m; a
        // path routed wrong is off by millimetres.
        EXPECT_NEAR(drawn, l_MTU, 7e-6)
            << model.name << " " << model.muscles[i].id << " at " << deg << " deg";
      }
    }
  }
}

TEST(ArmFigure, ForearmTurnsByTheElbowAngle) {
  const ArmModel model = test::femaleArm();
  const Eigen::Vector3d axis = toEigen(model.elbow.axis).normalized();
  const auto direction = [&](double deg) {
    const ArmFigure figure = armFigure(model, deg * kRadPerDeg);
    const FigureLine& forearm = figure.bodies.at(1);
    EXPECT_EQ(forearm.name, "forearm");
    const Eigen::Vector3d d = forearm.points.back() - forearm.points.front();
    return Eigen::Vector3d(d - d.dot(axis) * axis).normalized();
  };
  const Eigen::Vector3d d0 = direction(0.0);
  for (double deg : {30.0, 90.0, 140.0}) {
    const Eigen::Vector3d d = direction(deg);
    EXPECT_NEAR(std::atan2(d0.cross(d).dot(axis), d0.dot(d)) / kRadPerDeg, deg, 1e-9);
  }
  const ArmFigure figure = armFigure(model, 1.0);
  const FigureLine& upper = figure.bodies.at(0);
  EXPECT_EQ(upper.name, "upper_arm");
  // The upper arm stands against gravity.
  const Eigen::Vector3d g = toEigen(model.gravity_m_s2);
  EXPECT_NEAR(
      (upper.points.front() - upper.points.back()).normalized().dot(-g.normalized()), 1.0,
      1e-12);
}

}  // namespace
}  // namespace ehtm
