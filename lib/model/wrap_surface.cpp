#include "model/wrap_surface.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

namespace ehtm {

namespace {

double wrapTo2Pi(double a) {
  a = std::fmod(a, 2 * M_PI);
  return a < 0 ? a + 2 * M_PI : a;
}

// The plane cut: the ellipse o + e1 a cos th + e2 b sin th. For the
// cylinder the plane is the one through the centre normal to the axis; the
// path's axial rise is added afterwards.
struct Section {
  Eigen::Vector3d o, e1, e2;
  double a, b;
};

// Length of the ellipse's arc from th0 over the signed sweep.
double ellipseArc(const Section& c, double th0, double sweep) {
  if (c.a == c.b) return c.a * std::abs(sweep);  // a circle
  // 8-point Gauss-Legendre on pieces of at most pi/8: the integrand is
  // analytic, so this is exact to rounding for semi-axis ratios up to ~4.
  // The nodes come in pairs +-x_i (x_{7-i} = -x_i, same weight).
  static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290,
                                  0.7966664774136267, 0.9602898564975363};
  static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873,
                                  0.2223810344533745, 0.1012285362903763};
  const int pieces =
      std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / (M_PI / 8))));
  const double h = sweep / pieces;
  const double a2 = c.a * c.a, b2 = c.b * c.b;
  // a^2 sin^2 + b^2 cos^2 = (a^2 + b^2 - (a^2 - b^2) cos 2th) / 2, with
  // cos 2th at th = mid +- h x_i / 2 from cos and sin of 2 mid and h x_i.
  double ch[4], sh[4];
  for (int i = 0; i < 4; ++i) {
    ch[i] = std::cos(h * x[i]);
    sh[i] = std::sin(h * x[i]);
  }
  double sum = 0;
  for (int k = 0; k < pieces; ++k) {
    const double mid2 = 2 * (th0 + (k + 0.5) * h);
    const double c0 = std::cos(mid2), s0 = std::sin(mid2);
    for (int i = 0; i < 4; ++i) {
      const double plus = c0 * ch[i] - s0 * sh[i], minus = c0 * ch[i] + s0 * sh[i];
      sum += w[i] * (std::sqrt(0.5 * (a2 + b2 - (a2 - b2) * plus)) +
                     std::sqrt(0.5 * (a2 + b2 - (a2 - b2) * minus)));
    }
  }
  return 0.5 * std::abs(h) * sum;
}

// In the section's plane, relative to its centre.
Eigen::Vector2d inPlane(const Section& c, const Eigen::Vector3d& X) {
  return {(X - c.o).dot(c.e1), (X - c.o).dot(c.e2)};
}

Eigen::Vector2d onEllipse(const Section& c, double th) {
  return {c.a * std::cos(th), c.b * std::sin(th)};
}

// One way round in the plane: tangent parameters, the signed sweep between,
// and the lengths of the pieces.
struct Plan {
  double th1, sweep;
  double tan_p, tan_s, arc;  ///< [m] in the plane
  double total() const { return tan_p + arc + tan_s; }
};

Plan planarPlan(const Section& c, const Eigen::Vector2d& p, const Eigen::Vector2d& s,
                bool ccw, bool with_arc = true) {
  const Eigen::Vector2d P(p.x() / c.a, p.y() / c.b), S(s.x() / c.a, s.y() / c.b);
  const double phi_p = std::atan2(P.y(), P.x()), phi_s = std::atan2(S.y(), S.x());
  const double al_p = std::acos(1 / P.norm()), al_s = std::acos(1 / S.norm());
  Plan w;
  double th2;
  if (ccw) {
    w.th1 = phi_p + al_p;
    th2 = phi_s - al_s;
    w.sweep = wrapTo2Pi(th2 - w.th1);
  } else {
    w.th1 = phi_p - al_p;
    th2 = phi_s + al_s;
    w.sweep = -wrapTo2Pi(w.th1 - th2);
  }
  w.tan_p = (onEllipse(c, w.th1) - p).norm();
  w.tan_s = (s - onEllipse(c, th2)).norm();
  w.arc = with_arc ? ellipseArc(c, w.th1, w.sweep) : 0.0;
  return w;
}

struct Solved {
  Section section;
  Plan plan;
  bool cylinder;
  double z_p{0}, dz{0};  ///< cylinder: P's height and the rise to S [m]
  bool geodesic{true};
};

// The quadrant as (axis, sign); axis -1 for "all".
std::pair<int, double> quadrantAxis(WrapQuadrant q) {
  switch (q) {
    case WrapQuadrant::kAll:
      return {-1, 0.0};
    case WrapQuadrant::kPlusX:
      return {0, 1.0};
    case WrapQuadrant::kMinusX:
      return {0, -1.0};
    case WrapQuadrant::kPlusY:
      return {1, 1.0};
    case WrapQuadrant::kMinusY:
      return {1, -1.0};
    case WrapQuadrant::kPlusZ:
      return {2, 1.0};
    case WrapQuadrant::kMinusZ:
      return {2, -1.0};
  }
  return {-1, 0.0};
}

double side(double x) {
  return x >= 0 ? 1.0 : -1.0;
}

// The cut of the ellipsoid x^T D x = 1 by the plane through x0 with unit
// normal n, or nothing if the plane misses it. With U a basis of the plane,
// x = x0 + U y gives y^T M y + 2 b^T y + x0^T D x0 = 1, an ellipse about
// y_c = -M^-1 b whose axes are M's eigenvectors.
std::optional<Section> ellipsoidCut(const Eigen::Vector3d& axes,
                                    const Eigen::Vector3d& x0, const Eigen::Vector3d& n) {
  const Eigen::Vector3d u1 = n.unitOrthogonal(), u2 = n.cross(u1);
  Eigen::Matrix<double, 3, 2> U;
  U << u1, u2;
  const Eigen::DiagonalMatrix<double, 3> D(axes.cwiseInverse().cwiseAbs2());
  const Eigen::Matrix2d M = U.transpose() * D * U;
  const Eigen::Vector2d y_c = -M.inverse() * (U.transpose() * (D * x0));
  const double k = 1 - x0.dot(D * x0) + y_c.dot(M * y_c);
  if (!(k > 0)) return std::nullopt;
  const Eigen::Vector3d o = x0 + U * y_c;
  if (axes.x() == axes.y() && axes.y() == axes.z())
    return Section{o, u1, u2, std::sqrt(k) * axes.x(), std::sqrt(k) * axes.x()};
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  Section c;
  c.o = o;
  c.e1 = (U * eig.eigenvectors().col(0)).normalized();
  c.e2 = n.cross(c.e1);
  c.a = std::sqrt(k / eig.eigenvalues()(0));
  c.b = std::sqrt(k / c.e2.dot(D * c.e2));
  return c;
}

// The plane of the wrap: for a sphere or an ellipsoid with a quadrant, the
// one holding the segment and the quadrant's axis (the path goes over that
// side, and the plane turns smoothly with the segment); otherwise the one
// through the centre (a sphere's great circle).
std::optional<Section> planeCut(const WrapObject& o, const Eigen::Vector3d& P,
                                const Eigen::Vector3d& S, int quadrant_axis,
                                bool& geodesic) {
  geodesic = true;
  if (o.kind == WrapKind::kCylinder)
    return Section{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                   Eigen::Vector3d::UnitY(), o.radius_m, o.radius_m};
  const Eigen::Vector3d axes =
      o.kind == WrapKind::kSphere
          ? Eigen::Vector3d::Constant(o.radius_m)
          : Eigen::Vector3d(o.dimensions_m[0], o.dimensions_m[1], o.dimensions_m[2]);
  const double scale = P.norm() * S.norm();
  Eigen::Vector3d n = P.cross(S), x0 = Eigen::Vector3d::Zero();
  if (quadrant_axis >= 0) {
    const Eigen::Vector3d m = (S - P).cross(Eigen::Vector3d::Unit(quadrant_axis));
    if (m.norm() > 1e-9 * (S - P).norm()) {
      n = m;
      x0 = P;
    }
  }
  // Ends in line with the centre: any plane through them is a cut; take one
  // fixed by P alone.
  n = n.norm() > 1e-12 * scale ? n.normalized() : P.unitOrthogonal();
  const bool through_centre = std::abs(n.dot(x0)) <= 1e-12 * P.norm();
  const int zeros =
      (std::abs(n.x()) < 1e-12) + (std::abs(n.y()) < 1e-12) + (std::abs(n.z()) < 1e-12);
  const bool sphere = axes.x() == axes.y() && axes.y() == axes.z();
  geodesic = through_centre && (sphere || zeros >= 2);
  return ellipsoidCut(axes, x0, n);
}

std::optional<Solved> solve(const WrapObject& o, const Eigen::Vector3d& P,
                            const Eigen::Vector3d& S) {
  if (!o.active || !((S - P).squaredNorm() > 0)) return std::nullopt;  // nothing to wrap
  if (o.kind != WrapKind::kCylinder) {
    // A segment that passes outside the bounding sphere cannot cut it.
    const double r =
        o.kind == WrapKind::kSphere
            ? o.radius_m
            : std::max({o.dimensions_m[0], o.dimensions_m[1], o.dimensions_m[2]});
    const Eigen::Vector3d d = S - P;
    const double t = std::clamp(-P.dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((P + t * d).squaredNorm() >= r * r) return std::nullopt;
  }
  Solved out;
  out.cylinder = o.kind == WrapKind::kCylinder;
  const auto [k, sign] = quadrantAxis(o.quadrant);
  const std::optional<Section> cut = planeCut(o, P, S, k, out.geodesic);
  if (!cut) return std::nullopt;
  out.section = *cut;
  const Section& c = out.section;
  const Eigen::Vector2d p = inPlane(c, P), s = inPlane(c, S);
  const Eigen::Vector2d ps(p.x() / c.a, p.y() / c.b), ss(s.x() / c.a, s.y() / c.b);
  if (!(ps.norm() > 1 && ss.norm() > 1)) return std::nullopt;  // an end inside

  // Does the straight segment cut the object? (Its cut, scaled to a unit
  // circle, comes within 1 of the centre between the ends.)
  const Eigen::Vector2d d = ss - ps;
  const double t_scaled = -ps.dot(d) / d.squaredNorm();
  const bool cuts = t_scaled > 0 && t_scaled < 1 && (ps + t_scaled * d).norm() < 1;

  if (k < 0 || !out.cylinder) {
    if (!cuts) return std::nullopt;
  } else if (side(P[k]) == sign || side(S[k]) == sign) {
    // The straight line's nearest point to the centre (the axis).
    const Eigen::Vector2d d2 = s - p;
    const Eigen::Vector3d near = P + (-p.dot(d2) / d2.squaredNorm()) * (S - P);
    const bool wrong_side = side(P[k]) != side(S[k]) && side(near[k]) != sign;
    if (!cuts && !wrong_side) return std::nullopt;
  }

  // With a quadrant the side decides, and only its arc is needed.
  const bool by_side = k >= 0;
  Plan ccw = planarPlan(c, p, s, true, !by_side),
       cw = planarPlan(c, p, s, false, !by_side);
  bool use_ccw = ccw.total() <= cw.total();
  if (!by_side && out.cylinder && o.sense != WrapSense::kShorter) {
    use_ccw = o.sense == WrapSense::kPositive;  // about the cylinder's z axis
  } else if (by_side) {
    const auto reach = [&](const Plan& w) {
      const Eigen::Vector2d m = onEllipse(c, w.th1 + 0.5 * w.sweep);
      return sign * (c.o + m.x() * c.e1 + m.y() * c.e2)[k];
    };
    const double r_ccw = reach(ccw), r_cw = reach(cw);
    if (r_ccw != r_cw) {
      use_ccw = r_ccw > r_cw;
    } else {  // a tie: the shorter
      ccw.arc = ellipseArc(c, ccw.th1, ccw.sweep);
      cw.arc = ellipseArc(c, cw.th1, cw.sweep);
      use_ccw = ccw.total() <= cw.total();
    }
  }
  out.plan = use_ccw ? ccw : cw;
  if (by_side) out.plan.arc = ellipseArc(c, out.plan.th1, out.plan.sweep);
  if (out.cylinder) {
    out.z_p = P.z();
    out.dz = S.z() - P.z();
    const Plan& w = out.plan;
    const double half = 0.5 * o.length_m, slope = out.dz / w.total();
    const double z1 = out.z_p + slope * w.tan_p, z2 = out.z_p + slope * (w.tan_p + w.arc);
    if (std::abs(z1) > half && std::abs(z2) > half) return std::nullopt;
  }
  return out;
}

Eigen::Vector3d surfacePoint(const Solved& w, double f) {
  const Plan& pl = w.plan;
  const Eigen::Vector2d m = onEllipse(w.section, pl.th1 + f * pl.sweep);
  Eigen::Vector3d x = w.section.o + m.x() * w.section.e1 + m.y() * w.section.e2;
  if (w.cylinder)  // the rise is uniform along the unrolled path
    x.z() = w.z_p + w.dz * (pl.tan_p + f * pl.arc) / pl.total();
  return x;
}

}  // namespace

SurfaceWrap wrapOverSurface(const WrapObject& o, const Eigen::Vector3d& P,
                            const Eigen::Vector3d& S) {
  SurfaceWrap out;
  out.length_m = (S - P).norm();
  const std::optional<Solved> solved = solve(o, P, S);
  if (!solved) return out;
  const Solved& w = *solved;
  out.wrapped = true;
  out.geodesic = w.geodesic;
  out.normal = w.section.e1.cross(w.section.e2);
  out.t1 = surfacePoint(w, 0.0);
  out.t2 = surfacePoint(w, 1.0);
  const Plan& pl = w.plan;
  if (w.cylinder) {
    const double rise = w.dz / pl.total();  // axial metres per planar metre
    const double stretch = std::sqrt(1 + rise * rise);
    out.arc_m = pl.arc * stretch;
    out.length_m = pl.total() * stretch;
  } else {
    out.arc_m = pl.arc;
    out.length_m = pl.total();
  }
  return out;
}

std::vector<Eigen::Vector3d> surfaceArc(const WrapObject& o, const Eigen::Vector3d& P,
                                        const Eigen::Vector3d& S, int n) {
  const std::optional<Solved> solved = solve(o, P, S);
  if (!solved) return {};
  n = std::max(n, 2);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(surfacePoint(*solved, double(i) / (n - 1)));
  return out;
}

}  // namespace ehtm
