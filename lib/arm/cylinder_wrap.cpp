#include "arm/cylinder_wrap.h"

#include <Eigen/Geometry>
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

WrappedSegment wrapSegment(const WrapCylinder& c, const WrapEnd& from,
                           const Eigen::Vector3d& S) {
  const Eigen::Vector3d straight = S - from.x;
  const double straight_m = straight.norm();
  const Eigen::Vector3d along = straight / straight_m;
  WrappedSegment out{straight_m, false, along, along, c.center_m};
  const Eigen::Vector3d& a = c.axis;
  const Eigen::Vector3d &e1 = from.e1, &e2 = from.e2;
  const Eigen::Vector3d& p = from.p;
  const Eigen::Vector3d s = S - c.center_m;
  const Eigen::Vector2d& p2 = from.p2;
  const Eigen::Vector2d s2(s.dot(e1), s.dot(e2));
  const double R = c.radius_m;
  const double dp = from.distance_m, ds = s2.norm();
  if (!(dp > R && ds > R)) return out;  // an end inside: no wrap (documented limit)
  // Does the projected segment cut the circle?
  const Eigen::Vector2d d2 = s2 - p2;
  const double t = std::clamp(-p2.dot(d2) / d2.squaredNorm(), 0.0, 1.0);
  if ((p2 + t * d2).norm() >= R) return out;

  WrapEnd computed;
  if (!from.tangent) {
    computed = from;
    setTangent(c, computed);
  }
  const WrapEnd& start = from.tangent ? from : computed;
  const double phi_p = start.phi, phi_s = std::atan2(s2.y(), s2.x());
  const double alpha_p = start.alpha, alpha_s = std::acos(R / ds);
  const double tan_p = start.tangent_m, tan_s = std::sqrt(ds * ds - R * R);
  // Counter-clockwise (about the axis) and clockwise ways round.
  const double th1_ccw = phi_p + alpha_p, th2_ccw = phi_s - alpha_s;
  const double th1_cw = phi_p - alpha_p, th2_cw = phi_s + alpha_s;
  const double arc_ccw = wrapTo2Pi(th2_ccw - th1_ccw),
               arc_cw = wrapTo2Pi(th1_cw - th2_cw);
  const bool ccw = c.sense == WrapSense::kPositive ||
                   (c.sense == WrapSense::kShorter && arc_ccw <= arc_cw);
  const double th1 = ccw ? th1_ccw : th1_cw, th2 = ccw ? th2_ccw : th2_cw;
  const double arc = ccw ? arc_ccw : arc_cw;
  const double l2d = tan_p + R * arc + tan_s;
  const double dz = s.dot(a) - p.dot(a);
  out.length_m = std::sqrt(l2d * l2d + dz * dz);
  out.wrapped = true;
  const auto onCircle = [&](double th) {
    return Eigen::Vector2d(R * std::cos(th), R * std::sin(th));
  };
  const Eigen::Vector2d t1 = onCircle(th1), t2 = onCircle(th2);
  // Unrolled, the path rises dz over l2d uniformly: each straight part has
  // the axial slope dz / l2d.
  const double slope = dz / l2d;
  const Eigen::Vector2d first = (t1 - p2) / tan_p, last = (s2 - t2) / tan_s;
  out.u_start = (first.x() * e1 + first.y() * e2 + slope * a).normalized();
  out.u_end = (last.x() * e1 + last.y() * e2 + slope * a).normalized();
  const double z_mid = p.dot(a) + slope * (tan_p + 0.5 * R * arc);
  out.contact_point = c.center_m + z_mid * a;
  return out;
}

}  // namespace ehtm
