#pragma once
// What a picture of the arm needs at one elbow angle: each body as a line
// and each muscle's path as the polyline its force acts along, all in the
// upper-arm frame [m]. The paths follow the same rule as the dynamics (one
// segment crosses the elbow, over the wrapping cylinder if the muscle has
// one: arm/cylinder_wrap.h), so the drawn length plus the muscle's offset
// is its l_MTU. No Simbody here.
//
// The bodies are drawn as lines from the elbow centre: the upper arm against
// gravity, as long as its farthest path point is from the elbow; the forearm
// towards its centre of mass, as long as its farthest path point.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "arm/arm_model.h"

namespace ehtm {

struct FigureLine {
  std::string name;
  std::vector<Eigen::Vector3d> points;  ///< [m], upper-arm frame
};

struct ArmFigure {
  std::vector<FigureLine> bodies;   ///< "upper_arm" (shoulder to elbow), "forearm"
  std::vector<FigureLine> muscles;  ///< in model order, named by id
};

/// The arm at elbow angle q; a wrapped segment is drawn with arc_points on
/// the cylinder.
ArmFigure armFigure(const ArmModel& model, double angle_rad, int arc_points = 8);

}  // namespace ehtm
