#pragma once
// The elbow's kinematics as pure functions of its angle q. The forearm turns
// about the axis a through the elbow centre p_e: a forearm point p sits at
// p_e + R_a(q) (p - p_e). A muscle's path is its route: a constant part (its
// offset and the segments between two points on one body) plus the segments
// that cross the elbow, each straight or over the cylinder (cylinder_wrap.h),
// so that
//   l_MTU(q) = constant + sum over crossings of |segment|,
//   r(q) = sum over the crossings' forearm ends x of a . ((x - p_e) x f)
// (f the unit force the path applies at x; r > 0 flexes, and v_MTU = -r u).
// The Simbody path (via_point_path.h), the direct right-hand side
// (arm_dynamics.h), the static solver, the torque-angle relation and the
// calibration read paths from here. No Simbody.

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

#include "arm/arm_model.h"
#include "arm/cylinder_wrap.h"

namespace ehtm {

/// A path segment between a point on the upper arm and one on the forearm
/// (or back), each end in its body's frame [m].
struct ElbowCrossing {
  Eigen::Vector3d from, to;
  bool from_forearm{false}, to_forearm{false};
  std::optional<WrapEnd>
      fixed_from;  ///< a wrapped segment's upper-arm start, prepared once
};

/// One muscle's path: a constant part and its elbow crossings.
struct ElbowRoute {
  double constant_length_m{0.0};  ///< the offset plus the one-body segments [m]
  std::vector<ElbowCrossing> crossings;
  std::optional<WrapCylinder> wrap;  ///< in the upper-arm frame

  /// InputError if the path crosses the elbow more than kMaxElbowCrossings times.
  explicit ElbowRoute(const ArmMuscle& muscle);
  /// A crossing with its ends placed (both in the upper-arm frame).
  WrappedSegment segment(const ElbowCrossing& c, const Eigen::Vector3d& from,
                         const Eigen::Vector3d& to) const {
    return crossingSegment(wrap, c.fixed_from ? &*c.fixed_from : nullptr, from, to);
  }
};

/// A muscle path's length [m] and moment arm [m] (+ flexion) at an elbow angle.
struct PathKinematics {
  double length_m{};
  double moment_arm_m{};
};

class ElbowKinematics {
 public:
  explicit ElbowKinematics(const ArmModel& model);

  int muscleCount() const { return static_cast<int>(routes_.size()); }
  const ElbowRoute& route(int i) const { return routes_[i]; }
  /// R_a(q).
  Eigen::Matrix3d rotation(double q_rad) const;
  /// A forearm point, placed in the upper-arm frame at rotation R.
  Eigen::Vector3d place(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) const {
    return elbow_m_ + R * (p - elbow_m_);
  }
  PathKinematics path(int i, double q_rad) const { return path(i, rotation(q_rad)); }
  PathKinematics path(int i, const Eigen::Matrix3d& R) const;
  /// Every muscle's path at rotation R into out[0, muscleCount()), the same
  /// numbers as path(i, R), with each distinct elbow crossing computed once:
  /// the triceps' three heads share theirs over the cylinder (the direct
  /// right-hand side's way).
  void paths(const Eigen::Matrix3d& R, PathKinematics* out) const;
  /// The forearm's weight about the axis [N m] (+ flexion) at rotation R.
  double gravityTorque(const Eigen::Matrix3d& R) const;
  /// The torque about the axis of a force [N] at a forearm point [m].
  double forceTorque(const Eigen::Vector3d& p, const Eigen::Vector3d& force,
                     const Eigen::Matrix3d& R) const;
  /// The forearm's moment of inertia about the axis,
  /// I_a = a . I_com a + m |a x (c - p_e)|^2 [kg m^2].
  double inertia() const { return inertia_kg_m2_; }

 private:
  Eigen::Vector3d axis_, elbow_m_, com_m_, weight_N_;
  double inertia_kg_m2_{};
  std::vector<ElbowRoute> routes_;
  /// One crossing's length and moment-arm term.
  PathKinematics crossing(const ElbowRoute& route, const ElbowCrossing& c,
                          const Eigen::Matrix3d& R) const;
  /// The distinct crossings (route, crossing), in order of appearance: two
  /// with the same ends, bodies and cylinder are one.
  std::vector<std::pair<std::size_t, std::size_t>> distinct_;
  /// Per route and crossing: its index in distinct_.
  std::vector<std::vector<int>> distinct_of_;
};

}  // namespace ehtm
