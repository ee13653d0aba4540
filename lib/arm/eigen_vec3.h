#pragma once
// The model files' Vec3d as Eigen's Vector3d, for the code without Simbody
// (the direct right-hand side, the arm's figure, the report); arm/vec3.h adds
// the conversions to and from Simbody's Vec3.

#include <Eigen/Core>

#include "arm/arm_model.h"

namespace ehtm {

inline Eigen::Vector3d toEigen(const Vec3d& v) {
  return {v[0], v[1], v[2]};
}

}  // namespace ehtm
