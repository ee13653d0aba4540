#pragma once
// The one conversion between each pair of the project's 3-vector types: the
// model files' Vec3d (std::array, no dependencies), Simbody's SimTK::Vec3 and
// Eigen's Vector3d (the wrapping geometry).

#include <Simbody.h>

#include <Eigen/Core>

#include "arm/arm_model.h"
#include "arm/eigen_vec3.h"

namespace ehtm {

inline SimTK::Vec3 toSimTK(const Vec3d& v) {
  return {v[0], v[1], v[2]};
}
inline SimTK::Vec3 toSimTK(const Eigen::Vector3d& v) {
  return {v[0], v[1], v[2]};
}
inline Eigen::Vector3d toEigen(const SimTK::Vec3& v) {
  return {v[0], v[1], v[2]};
}

}  // namespace ehtm
