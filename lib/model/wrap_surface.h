#pragma once
// A straight path segment from P to S over one of OpenSim's wrap objects
// (cylinder, sphere, ellipsoid), in the wrap object's own frame. No Simbody.
//
// The wrapped path runs P -> t1, along the surface, t2 -> S, in a plane cut
// of the surface, where every piece of it is solved in closed form:
//  - cylinder (radius R, axis z): the plane normal to the axis; the planar
//    path (tangents to the circle and the arc between) rises along z
//    uniformly with its unrolled length, so the whole is a helix-joined
//    geodesic: L = sqrt(L_2d^2 + dz^2).
//  - sphere and ellipsoid: without a quadrant, the plane through P, S and
//    the centre; with one, the plane holding the segment and the
//    quadrant's axis (it turns smoothly with the segment where the centre
//    plane would spin about a segment passing near the centre). The plane
//    cuts an ellipse (through the centre of a sphere: the great circle, the
//    geodesic); the tangent points from an outside point p are where
//    (p_x/a) cos th + (p_y/b) sin th = 1 on the ellipse (a cos th, b sin th)
//    about the cut's centre, and the arc's length is integrated
//    (Gauss-Legendre). Through the centre of an ellipsoid in a principal
//    plane this is the geodesic, and a path close to it otherwise
//    (OpenSim's iterative methods look for the geodesic; docs/opensim.md
//    says how the two differ).
//
// When it wraps, following OpenSim's rules: a path with an end inside the
// object (or of zero length) does not wrap. A sphere or an ellipsoid wraps the path when
// the straight segment cuts it, on the shorter side, or with a quadrant (+x, -y, ...) on
// the side whose arc reaches furthest into it. A cylinder without a quadrant does the
// same; with one, the path must pass on that side: it also wraps when the ends lie on
// both sides and the straight line passes on the wrong one, and when both ends lie on the
// wrong side. A cylinder wraps only if a tangent point lies within its length.

#include <Eigen/Core>

#include <vector>

#include "model/multibody_model.h"

namespace ehtm {

struct SurfaceWrap {
  bool wrapped{false};
  Eigen::Vector3d t1{Eigen::Vector3d::Zero()}, t2{Eigen::Vector3d::Zero()};  ///< [m]
  double arc_m{0};     ///< along the surface from t1 to t2
  double length_m{0};  ///< |P t1| + arc + |t2 S|, or |P S| when it does not wrap
  /// Whether the wrapped path is a geodesic (its length stationary under
  /// moving t1 and t2 on the surface), so that tension pulls the object at t1
  /// and t2 along the free segments exactly: cylinders, spheres, ellipsoids
  /// with three equal semi-axes or in a principal plane.
  bool geodesic{true};
  /// The plane of the wrap (unit normal). Moving P or S within it keeps the
  /// cut, so that the length's gradient there is the free segments'
  /// direction (the envelope theorem); only moves along the normal turn it.
  Eigen::Vector3d normal{Eigen::Vector3d::UnitZ()};
};

/// P and S in the wrap object's frame [m]; `o` as read (its frame is not used).
SurfaceWrap wrapOverSurface(const WrapObject& o, const Eigen::Vector3d& P,
                            const Eigen::Vector3d& S);

/// The wrapped arc as points on the surface from t1 to t2 (n >= 2 of them),
/// in the wrap object's frame; empty when the segment does not wrap. Its
/// chords sum to arc_m as n grows.
std::vector<Eigen::Vector3d> surfaceArc(const WrapObject& o, const Eigen::Vector3d& P,
                                        const Eigen::Vector3d& S, int n);

}  // namespace ehtm
