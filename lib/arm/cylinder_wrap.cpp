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

}  // namespace

WrappedSegment wrapSegment(const WrapCylinder& c, const Eigen::Vector3d& P,
                           const Eigen::Vector3d& S) {
  const Eigen::Vector3d straight = S - P;
  WrappedSegment out{straight.norm(), false, straight.normalized(), straight.normalized(),
                     c.center_m};
  // A frame (e1, e2, axis) at the centre.
  const Eigen::Vector3d& a = c.axis;
  const Eigen::Vector3d e1 = a.unitOrthogonal();
  const Eigen::Vector3d e2 = a.cross(e1);
  const Eigen::Vector3d p = P - c.center_m, s = S - c.center_m;
  const Eigen::Vector2d p2(p.dot(e1), p.dot(e2)), s2(s.dot(e1), s.dot(e2));
  const double R = c.radius_m;
  const double dp = p2.norm(), ds = s2.norm();
  if (!(dp > R && ds > R)) return out;  // an end inside: no wrap (documented limit)
  // Does the projected segment cut the circle?
  const Eigen::Vector2d d2 = s2 - p2;
  const double t = std::clamp(-p2.dot(d2) / d2.squaredNorm(), 0.0, 1.0);
  if ((p2 + t * d2).norm() >= R) return out;

  const double phi_p = std::atan2(p2.y(), p2.x()), phi_s = std::atan2(s2.y(), s2.x());
  const double alpha_p = std::acos(R / dp), alpha_s = std::acos(R / ds);
  const double tan_p = std::sqrt(dp * dp - R * R), tan_s = std::sqrt(ds * ds - R * R);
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
