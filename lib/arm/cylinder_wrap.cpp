#include "arm/cylinder_wrap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ehtm {

namespace {

double wrapTo2Pi(double a) {
  const double two_pi = 2 * M_PI;
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

WrapEnd wrapEnd(const WrapCylinder& c, const Eigen::Vector3d& X) {
  WrapEnd w;
  // A frame (e1, e2, axis) at the centre.
  w.e1 = c.axis.unitOrthogonal();
  w.e2 = c.axis.cross(w.e1);
  w.x = X;
  w.p = X - c.center_m;
  w.p2 = Eigen::Vector2d(w.p.dot(w.e1), w.p.dot(w.e2));
  w.distance_m = w.p2.norm();
  return w;
}

void setTangent(const WrapCylinder& c, WrapEnd& w) {
  const double R = c.radius_m, d = w.distance_m;
  w.phi = std::atan2(w.p2.y(), w.p2.x());
  w.alpha = std::acos(R / d);
  w.tangent_m = std::sqrt(d * d - R * R);
  w.tangent = true;
}

}  // namespace

WrapEnd preparedWrapEnd(const WrapCylinder& c, const Eigen::Vector3d& X) {
  WrapEnd w = wrapEnd(c, X);
  if (w.distance_m > c.radius_m) setTangent(c, w);
  return w;
}

WrappedSegment crossingSegment(const std::optional<WrapCylinder>& cylinder,
                               const WrapEnd* prepared_start, const Eigen::Vector3d& P,
                               const Eigen::Vector3d& S) {
  if (cylinder) {
    return prepared_start ? wrapSegment(*cylinder, *prepared_start, S)
                          : wrapSegment(*cylinder, P, S);
  }
  const Eigen::Vector3d d = S - P;
  const double length = d.norm();
  const Eigen::Vector3d u = d / length;
  return {length, false, u, u, P};
}

WrappedSegment wrapSegment(const WrapCylinder& c, const Eigen::Vector3d& P,
                           const Eigen::Vector3d& S) {
  return wrapSegment(c, wrapEnd(c, P), S);
}

namespace {

// The geodesic's plan in the plane normal to the axis: where it touches the
// circle first and last (th1, th2) and the arc between, or nothing when the
// straight segment misses the cylinder. Both the length (wrapSegment) and
// the drawn path (wrapPolyline) follow from it.
struct WrapPlan {
  Eigen::Vector3d s;     ///< S - centre
  Eigen::Vector2d s2;    ///< its projection
  double th1, th2, arc;  ///< tangent angles and the arc between [rad]
  double tan_p, tan_s;   ///< tangent lengths [m]
  double l2d, dz;        ///< the unrolled path's planar and axial extents [m]
  bool ccw;              ///< counter-clockwise about the axis from P
};

std::optional<WrapPlan> wrapPlan(const WrapCylinder& c, const WrapEnd& from,
                                 const Eigen::Vector3d& S) {
  const Eigen::Vector3d &e1 = from.e1, &e2 = from.e2;
  WrapPlan w;
  w.s = S - c.center_m;
  w.s2 = Eigen::Vector2d(w.s.dot(e1), w.s.dot(e2));
  const Eigen::Vector2d& p2 = from.p2;
  const double R = c.radius_m;
  const double dp = from.distance_m, ds = w.s2.norm();
  if (!(dp > R && ds > R))
    return std::nullopt;  // an end inside: no wrap (documented limit)
  // Does the projected segment cut the circle?
  const Eigen::Vector2d d2 = w.s2 - p2;
  const double t = std::clamp(-p2.dot(d2) / d2.squaredNorm(), 0.0, 1.0);
  if ((p2 + t * d2).norm() >= R) return std::nullopt;

  WrapEnd computed;
  if (!from.tangent) {
    computed = from;
    setTangent(c, computed);
  }
  const WrapEnd& start = from.tangent ? from : computed;
  const double phi_p = start.phi, phi_s = std::atan2(w.s2.y(), w.s2.x());
  const double alpha_p = start.alpha, alpha_s = std::acos(R / ds);
  w.tan_p = start.tangent_m;
  w.tan_s = std::sqrt(ds * ds - R * R);
  // Counter-clockwise (about the axis) and clockwise ways round.
  const double th1_ccw = phi_p + alpha_p, th2_ccw = phi_s - alpha_s;
  const double th1_cw = phi_p - alpha_p, th2_cw = phi_s + alpha_s;
  const double arc_ccw = wrapTo2Pi(th2_ccw - th1_ccw),
               arc_cw = wrapTo2Pi(th1_cw - th2_cw);
  const bool ccw = c.sense == WrapSense::kPositive ||
                   (c.sense == WrapSense::kShorter && arc_ccw <= arc_cw);
  w.ccw = ccw;
  w.th1 = ccw ? th1_ccw : th1_cw;
  w.th2 = ccw ? th2_ccw : th2_cw;
  w.arc = ccw ? arc_ccw : arc_cw;
  w.l2d = w.tan_p + R * w.arc + w.tan_s;
  w.dz = w.s.dot(c.axis) - from.p.dot(c.axis);
  return w;
}

}  // namespace

WrappedSegment wrapSegment(const WrapCylinder& c, const WrapEnd& from,
                           const Eigen::Vector3d& S) {
  const Eigen::Vector3d straight = S - from.x;
  const double straight_m = straight.norm();
  const Eigen::Vector3d along = straight / straight_m;
  WrappedSegment out{straight_m, false, along, along, c.center_m};
  const std::optional<WrapPlan> plan = wrapPlan(c, from, S);
  if (!plan) return out;
  const WrapPlan& w = *plan;
  const Eigen::Vector3d& a = c.axis;
  const Eigen::Vector3d &e1 = from.e1, &e2 = from.e2;
  const double R = c.radius_m;
  out.length_m = std::sqrt(w.l2d * w.l2d + w.dz * w.dz);
  out.wrapped = true;
  const auto onCircle = [&](double th) {
    return Eigen::Vector2d(R * std::cos(th), R * std::sin(th));
  };
  const Eigen::Vector2d t1 = onCircle(w.th1), t2 = onCircle(w.th2);
  // Unrolled, the path rises dz over l2d uniformly: each straight part has
  // the axial slope dz / l2d.
  const double slope = w.dz / w.l2d;
  const Eigen::Vector2d first = (t1 - from.p2) / w.tan_p, last = (w.s2 - t2) / w.tan_s;
  out.u_start = (first.x() * e1 + first.y() * e2 + slope * a).normalized();
  out.u_end = (last.x() * e1 + last.y() * e2 + slope * a).normalized();
  const double z_mid = from.p.dot(a) + slope * (w.tan_p + 0.5 * R * w.arc);
  out.contact_point = c.center_m + z_mid * a;
  return out;
}

std::vector<Eigen::Vector3d> wrapPolyline(const WrapCylinder& c, const Eigen::Vector3d& P,
                                          const Eigen::Vector3d& S, int arc_points) {
  const WrapEnd from = wrapEnd(c, P);
  const std::optional<WrapPlan> plan = wrapPlan(c, from, S);
  if (!plan) return {P, S};
  const WrapPlan& w = *plan;
  const double R = c.radius_m;
  const double sense = w.ccw ? 1.0 : -1.0;
  const double slope = w.dz / w.l2d, z_p = from.p.dot(c.axis);
  std::vector<Eigen::Vector3d> out{P};
  const int n = std::max(arc_points, 2);
  for (int k = 0; k < n; ++k) {
    const double f = static_cast<double>(k) / (n - 1);
    const double th = w.th1 + sense * f * w.arc;
    const double z = z_p + slope * (w.tan_p + f * R * w.arc);
    out.push_back(c.center_m + R * std::cos(th) * from.e1 + R * std::sin(th) * from.e2 +
                  z * c.axis);
  }
  out.push_back(S);
  return out;
}

}  // namespace ehtm
