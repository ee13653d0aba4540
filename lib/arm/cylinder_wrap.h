#pragma once
// A straight muscle segment from P to S that wraps over a cylinder (radius R,
// axis through c along a) when the segment, projected along the axis, would
// cut the circle: the path then runs P -> T1, along the surface, T2 -> S.
// The shortest such path is a geodesic: unrolled, the two tangent lines and
// the arc are one straight line, so its length is
//   L = sqrt(L_2d^2 + dz^2),   L_2d = |P T1| + R |arc| + |T2 S|  (in the
// plane normal to a), dz = the axial distance from P to S.
// The way round is fixed (positive or negative sense about the axis), or the
// shorter of the two ("quadrant all" in OpenSim). A fixed sense keeps the
// path on its anatomical side: past about 180 deg of wrap the shorter way
// flips to the other side of the cylinder, and with it the sign of the
// moment arm (the shared geometry shows this for the triceps at 147.5 deg).
// Either way the wrap joins the straight segment continuously where it
// begins. The cylinder is taken as infinitely long. No Simbody here.

#include <Eigen/Core>

#include <optional>
#include <vector>

#include "arm/arm_model.h"  // WrapSense

namespace ehtm {

struct WrapCylinder {
  Eigen::Vector3d center_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d axis{Eigen::Vector3d::UnitZ()};  ///< unit
  double radius_m{0.0};
  WrapSense sense{WrapSense::kShorter};  ///< kPositive: counter-clockwise about `axis`
};

struct WrappedSegment {
  double length_m;
  bool wrapped;
  Eigen::Vector3d u_start;  ///< unit path direction leaving P
  Eigen::Vector3d u_end;    ///< unit path direction arriving at S
  Eigen::Vector3d
      contact_point;  ///< on the axis, between the tangent points (wrapped only)
};

/// One end of a segment seen from the cylinder: its position relative to
/// the centre, its projection onto the plane normal to the axis (in the
/// frame e1, e2 of that plane), and, once `tangent` is set, the angles and
/// tangent length a wrap needs. An end fixed to the cylinder's body (a via
/// point on the upper arm) is prepared once instead of at every evaluation.
struct WrapEnd {
  Eigen::Vector3d e1, e2;  ///< the plane's frame (unit, with the axis right-handed)
  Eigen::Vector3d x;       ///< the end [m]
  Eigen::Vector3d p;       ///< end - centre [m]
  Eigen::Vector2d p2;      ///< its projection [m]
  double distance_m{};     ///< |p2|
  bool tangent{false};     ///< phi, alpha and tangent_m are set
  double phi{}, alpha{};   ///< the projection's angle, and the tangent's half-angle [rad]
  double tangent_m{};      ///< length of the tangent from the end to the circle [m]
};
/// The end X prepared: its projection, and its tangent if it lies outside
/// the cylinder.
WrapEnd preparedWrapEnd(const WrapCylinder& cylinder, const Eigen::Vector3d& X);

/// P, S and the cylinder in one frame. P and S must lie outside the cylinder.
WrappedSegment wrapSegment(const WrapCylinder& cylinder, const Eigen::Vector3d& P,
                           const Eigen::Vector3d& S);
/// The same with P prepared (preparedWrapEnd): the same numbers.
WrappedSegment wrapSegment(const WrapCylinder& cylinder, const WrapEnd& P,
                           const Eigen::Vector3d& S);

/// The same geodesic as points for drawing: P, the first tangent point,
/// arc_points (at least 2) along the surface ending at the second tangent
/// point, S; or just P and S when it does not wrap. Its chords sum to
/// wrapSegment's length as arc_points grows.
std::vector<Eigen::Vector3d> wrapPolyline(const WrapCylinder& cylinder,
                                          const Eigen::Vector3d& P,
                                          const Eigen::Vector3d& S, int arc_points);

/// A muscle path's segment from P to S across the elbow: over the cylinder
/// if the path has one (from P's prepared end if given), else straight
/// (length |S - P|, both directions (S - P) / length). The one rule of the
/// Simbody path (arm/via_point_path.h) and the direct right-hand side
/// (arm/arm_dynamics.h).
WrappedSegment crossingSegment(const std::optional<WrapCylinder>& cylinder,
                               const WrapEnd* prepared_start, const Eigen::Vector3d& P,
                               const Eigen::Vector3d& S);

}  // namespace ehtm
