// Wrapping over OpenSim's wrap objects (model/wrap_surface.h) against
// OpenSim 4.5's own cylinder test cases and closed forms: a cylinder's straight and
// wrapped cases with their tangent lengths and arcs, the helix's unrolled length, each
// quadrant, the far-side wrap, a cylinder's length; a sphere's great circle; an ellipsoid
// equal to the sphere; an ellipsoid's principal-plane cut against a brute-force shortest
// path round the ellipse; a path that only touches.

#include "model/wrap_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace ehtm {
namespace {

using V = Eigen::Vector3d;

WrapObject cylinder(double R, WrapQuadrant q = WrapQuadrant::kAll, double length = 1.0) {
  WrapObject o;
  o.kind = WrapKind::kCylinder;
  o.radius_m = R;
  o.length_m = length;
  o.quadrant = q;
  return o;
}

WrapObject sphere(double R, WrapQuadrant q = WrapQuadrant::kAll) {
  WrapObject o;
  o.kind = WrapKind::kSphere;
  o.radius_m = R;
  o.quadrant = q;
  return o;
}

WrapObject ellipsoid(double a, double b, double c, WrapQuadrant q = WrapQuadrant::kAll) {
  WrapObject o;
  o.kind = WrapKind::kEllipsoid;
  o.dimensions_m = {a, b, c};
  o.quadrant = q;
  return o;
}

// Tangent-arc-tangent in a plane round a circle of radius R centred at the
// origin, for ends at distances dp, ds an angle gamma apart, the way round
// that sweeps the angle gamma (the shorter for gamma < pi).
double circleWrap(double R, double dp, double ds, double gamma) {
  return std::sqrt(dp * dp - R * R) + std::sqrt(ds * ds - R * R) +
         R * (gamma - std::acos(R / dp) - std::acos(R / ds));
}

double angleBetween(const V& a, const V& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

TEST(WrapSurface, ACylinderThatTheSegmentMissesLeavesItStraight) {
  const V P(-0.05, 0.03, 0.0), S(0.05, 0.025, 0.01);
  const SurfaceWrap w = wrapOverSurface(cylinder(0.02), P, S);
  EXPECT_FALSE(w.wrapped);
  EXPECT_DOUBLE_EQ(w.length_m, (S - P).norm());
}

TEST(WrapSurface, ACylinderWrapsASegmentThroughItByTangentsAndTheShorterArc) {
  const double R = 0.02;
  const V P(-0.06, 0.01, 0.0), S(0.05, -0.004, 0.0);
  const SurfaceWrap w = wrapOverSurface(cylinder(R), P, S);
  ASSERT_TRUE(w.wrapped);
  // Tangent points on the circle, perpendicular to their tangent lines.
  EXPECT_NEAR(w.t1.head<2>().norm(), R, 1e-15);
  EXPECT_NEAR(w.t2.head<2>().norm(), R, 1e-15);
  EXPECT_NEAR((w.t1 - P).dot(w.t1), 0.0, 1e-15);
  EXPECT_NEAR((S - w.t2).dot(w.t2), 0.0, 1e-15);
  const double gamma = angleBetween(P, S);
  EXPECT_NEAR(w.length_m, circleWrap(R, P.norm(), S.norm(), gamma), 1e-15);
  EXPECT_NEAR(w.arc_m, R * angleBetween(w.t1, w.t2), 1e-15);
  EXPECT_GT(w.t1.y(), 0.0);  // the shorter way is over the top (P lies above)
}

TEST(WrapSurface, ACylinderLiftsThePlanarPathIntoAHelixOfTheUnrolledLength) {
  const double R = 0.02;
  const V P(-0.06, 0.01, -0.03), S(0.05, -0.004, 0.02);
  const SurfaceWrap w = wrapOverSurface(cylinder(R, WrapQuadrant::kAll, 0.2), P, S);
  ASSERT_TRUE(w.wrapped);
  const V p(P.x(), P.y(), 0), s(S.x(), S.y(), 0);
  const double planar = circleWrap(R, p.norm(), s.norm(), angleBetween(p, s));
  const double dz = S.z() - P.z();
  EXPECT_NEAR(w.length_m, std::hypot(planar, dz), 1e-15);
  // The pieces add up: the straight parts plus the helical arc.
  EXPECT_NEAR((w.t1 - P).norm() + w.arc_m + (S - w.t2).norm(), w.length_m, 1e-15);
  // One slope throughout: rise over planar length is the same on each piece.
  const double slope = dz / planar;
  EXPECT_NEAR((w.t1.z() - P.z()) / (w.t1 - P).head<2>().norm(), slope, 1e-12);
  EXPECT_NEAR((S.z() - w.t2.z()) / (S - w.t2).head<2>().norm(), slope, 1e-12);
}

TEST(WrapSurface, ACylinderAgreesWithOpenSimsOwnTestCases) {
  // opensim-core's OpenSim/Tests/Wrapping/testWrapCylinder.cpp: its
  // perpendicular cases (unit radius, length 10, quadrant all), the tangent
  // points and the wrapped arc's length as OpenSim 4.5 computes them, each
  // also with the ends swapped.
  struct Case {
    V P, S, t1, t2;
    double arc;
  };
  for (const Case& c : {Case{{2, 0.9, 0},
                             {-2, 1.0, 0},
                             {0.0505759009075089, 0.998720220205536, 0},
                             {0, 1, 0},
                             0.0505974872969326},
                        Case{{2, -2, 0},
                             {-2, 2.1, 0},
                             {0.911437827766147, 0.411437827766148, 0},
                             {0.441911556159668, 0.897058624913969, 0},
                             0.689036814042993}}) {
    for (bool swapped : {false, true}) {
      const V& P = swapped ? c.S : c.P;
      const V& S = swapped ? c.P : c.S;
      const SurfaceWrap w =
          wrapOverSurface(cylinder(1.0, WrapQuadrant::kAll, 10.0), P, S);
      ASSERT_TRUE(w.wrapped);
      EXPECT_NEAR((w.t1 - (swapped ? c.t2 : c.t1)).norm(), 0.0, 1e-14);
      EXPECT_NEAR((w.t2 - (swapped ? c.t1 : c.t2)).norm(), 0.0, 1e-14);
      EXPECT_NEAR(w.arc_m, c.arc, 1e-14);
    }
  }
}

TEST(WrapSurface, EachQuadrantSendsThePathRoundItsOwnSide) {
  const double R = 0.02;
  const V P(-0.06, 0.0, 0.0), S(0.06, 0.0, 0.0);  // straight through the centre
  const double both = circleWrap(R, 0.06, 0.06, M_PI);
  const SurfaceWrap up = wrapOverSurface(cylinder(R, WrapQuadrant::kPlusY), P, S);
  const SurfaceWrap down = wrapOverSurface(cylinder(R, WrapQuadrant::kMinusY), P, S);
  ASSERT_TRUE(up.wrapped && down.wrapped);
  EXPECT_GT(up.t1.y(), 0.0);
  EXPECT_GT(up.t2.y(), 0.0);
  EXPECT_LT(down.t1.y(), 0.0);
  EXPECT_LT(down.t2.y(), 0.0);
  EXPECT_NEAR(up.length_m, both, 1e-15);
  EXPECT_NEAR(down.length_m, both, 1e-15);
  // Ends above and below, along x: +x and -x decide the same way.
  const V A(0.0, -0.06, 0.0), B(0.0, 0.06, 0.0);
  EXPECT_GT(wrapOverSurface(cylinder(R, WrapQuadrant::kPlusX), A, B).t1.x(), 0.0);
  EXPECT_LT(wrapOverSurface(cylinder(R, WrapQuadrant::kMinusX), A, B).t1.x(), 0.0);
}

TEST(WrapSurface, AQuadrantOnTheFarSideWrapsALineThatMissesACylinderOnly) {
  const double R = 0.02;
  const V P(-0.04, 0.03, 0.0), S(0.04, 0.03, 0.0);  // passes above, clear of it
  EXPECT_FALSE(wrapOverSurface(cylinder(R), P, S).wrapped);
  EXPECT_FALSE(wrapOverSurface(cylinder(R, WrapQuadrant::kPlusY), P, S).wrapped);
  // Both ends on the wrong side of -y: the path must go round underneath,
  // sweeping the reflex angle between the ends.
  const SurfaceWrap w = wrapOverSurface(cylinder(R, WrapQuadrant::kMinusY), P, S);
  ASSERT_TRUE(w.wrapped);
  EXPECT_LT(w.t1.y(), 0.0);
  EXPECT_NEAR(w.length_m,
              circleWrap(R, P.norm(), S.norm(), 2 * M_PI - angleBetween(P, S)), 1e-15);
  // A sphere or an ellipsoid in the same place wraps only what cuts it.
  EXPECT_FALSE(wrapOverSurface(sphere(R, WrapQuadrant::kMinusY), P, S).wrapped);
  EXPECT_FALSE(wrapOverSurface(ellipsoid(R, R, R, WrapQuadrant::kMinusY), P, S).wrapped);
}

TEST(WrapSurface, ACylinderDoesNotWrapWhereBothTangentPointsLieBeyondItsLength) {
  const double R = 0.02;
  const V P(-0.06, 0.01, 0.2), S(0.05, -0.004, 0.21);
  EXPECT_TRUE(wrapOverSurface(cylinder(R, WrapQuadrant::kAll, 1.0), P, S).wrapped);
  EXPECT_FALSE(wrapOverSurface(cylinder(R, WrapQuadrant::kAll, 0.1), P, S).wrapped);
}

TEST(WrapSurface, AnEndInsideTheObjectDoesNotWrap) {
  const V P(-0.01, 0.0, 0.0), S(0.06, 0.0, 0.0);
  EXPECT_FALSE(wrapOverSurface(cylinder(0.02), P, S).wrapped);
  EXPECT_FALSE(wrapOverSurface(sphere(0.02), P, S).wrapped);
  EXPECT_FALSE(wrapOverSurface(ellipsoid(0.03, 0.02, 0.02), P, S).wrapped);
  // Nor does a segment of zero length, on any side of any object.
  for (const WrapObject& o : {cylinder(0.02, WrapQuadrant::kMinusY), sphere(0.02),
                              ellipsoid(0.03, 0.02, 0.02, WrapQuadrant::kPlusX)})
    EXPECT_FALSE(wrapOverSurface(o, S, S).wrapped);
}

TEST(WrapSurface, ASphereWrapsAlongTheGreatCircleThroughBothEnds) {
  const double R = 0.025;
  const V P(-0.07, 0.012, 0.02), S(0.05, -0.01, -0.015);
  const SurfaceWrap w = wrapOverSurface(sphere(R), P, S);
  ASSERT_TRUE(w.wrapped);
  EXPECT_TRUE(w.geodesic);
  EXPECT_NEAR(w.t1.norm(), R, 1e-15);
  EXPECT_NEAR(w.t2.norm(), R, 1e-15);
  const V n = P.cross(S).normalized();  // the great circle's plane
  EXPECT_NEAR(w.t1.dot(n), 0.0, 1e-15);
  EXPECT_NEAR(w.t2.dot(n), 0.0, 1e-15);
  EXPECT_NEAR((w.t1 - P).dot(w.t1), 0.0, 1e-15);
  EXPECT_NEAR(w.length_m, circleWrap(R, P.norm(), S.norm(), angleBetween(P, S)), 1e-15);
  EXPECT_NEAR(w.arc_m, R * angleBetween(w.t1, w.t2), 1e-15);
}

TEST(WrapSurface, AnEllipsoidWithEqualAxesIsTheSphere) {
  const double R = 0.025;
  const V P(-0.07, 0.012, 0.02), S(0.05, -0.01, -0.015);
  for (WrapQuadrant q :
       {WrapQuadrant::kAll, WrapQuadrant::kPlusZ, WrapQuadrant::kMinusY}) {
    const SurfaceWrap s = wrapOverSurface(sphere(R, q), P, S);
    const SurfaceWrap e = wrapOverSurface(ellipsoid(R, R, R, q), P, S);
    ASSERT_EQ(s.wrapped, e.wrapped);
    EXPECT_NEAR(e.length_m, s.length_m, 1e-15);
    EXPECT_NEAR((e.t1 - s.t1).norm(), 0.0, 1e-15);
    EXPECT_NEAR((e.t2 - s.t2).norm(), 0.0, 1e-15);
  }
}

// The shortest way from p over the top of the ellipse (a cos t, b sin t) to
// s, independently: the upper boundary of the convex hull of p, s and many
// points of the ellipse (Andrew's monotone chain), for p left of the
// ellipse and s right of it. The chords make it shorter by O(1/n^2).
double hullOverTheTop(double a, double b, const Eigen::Vector2d& p,
                      const Eigen::Vector2d& s) {
  const int n = 100000;
  std::vector<Eigen::Vector2d> pts{p};
  for (int k = n; k >= 0; --k) {  // x increasing
    const double t = M_PI * k / n;
    pts.emplace_back(a * std::cos(t), b * std::sin(t));
  }
  pts.push_back(s);
  std::vector<Eigen::Vector2d> hull;
  for (const Eigen::Vector2d& q : pts) {
    while (hull.size() >= 2) {
      const Eigen::Vector2d u = hull[hull.size() - 1] - hull[hull.size() - 2],
                            v = q - hull.back();
      if (u.x() * v.y() - u.y() * v.x() < 0) break;  // a right turn keeps the hull convex
      hull.pop_back();
    }
    hull.push_back(q);
  }
  double length = 0;
  for (std::size_t k = 1; k < hull.size(); ++k) length += (hull[k] - hull[k - 1]).norm();
  return length;
}

TEST(WrapSurface, AnEllipsoidsPrincipalCutIsTheShortestPathRoundItsEllipse) {
  const double a = 0.035, b = 0.02, c = 0.015;
  const V P(-0.06, 0.008, 0.0), S(0.05, 0.01, 0.0);  // in the z = 0 principal plane
  const SurfaceWrap w = wrapOverSurface(ellipsoid(a, b, c, WrapQuadrant::kPlusY), P, S);
  ASSERT_TRUE(w.wrapped);
  EXPECT_TRUE(w.geodesic);
  for (const V& t : {w.t1, w.t2}) {
    EXPECT_NEAR(t.z(), 0.0, 1e-15);
    EXPECT_NEAR(std::pow(t.x() / a, 2) + std::pow(t.y() / b, 2), 1.0, 1e-13);
  }
  const double hull = hullOverTheTop(a, b, P.head<2>(), S.head<2>());
  EXPECT_GE(w.length_m, hull);
  EXPECT_NEAR(w.length_m, hull, 1e-11);
  // The cut of the other principal plane with the same ends turned into it.
  const V Py(0.0, P.x(), P.y()), Sy(0.0, S.x(), S.y());
  const SurfaceWrap u = wrapOverSurface(ellipsoid(c, a, b, WrapQuadrant::kPlusZ), Py, Sy);
  ASSERT_TRUE(u.wrapped);
  EXPECT_NEAR(u.length_m, w.length_m, 1e-13);
}

TEST(WrapSurface, AnEllipsoidOffItsPrincipalPlanesKeepsToThePlaneCutAndSaysSo) {
  const double a = 0.035, b = 0.02, c = 0.02;
  const V P(-0.06, 0.012, 0.02), S(0.05, -0.01, -0.015);
  const SurfaceWrap w = wrapOverSurface(ellipsoid(a, b, c), P, S);
  ASSERT_TRUE(w.wrapped);
  EXPECT_FALSE(w.geodesic);
  const V n = P.cross(S).normalized();
  for (const V& t : {w.t1, w.t2}) {
    EXPECT_NEAR(t.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(std::pow(t.x() / a, 2) + std::pow(t.y() / b, 2) + std::pow(t.z() / c, 2),
                1.0, 1e-13);
  }
  // Longer than the straight line, shorter than round the enclosing sphere.
  EXPECT_GT(w.length_m, (S - P).norm());
  EXPECT_LT(w.length_m, wrapOverSurface(sphere(a), P, S).length_m);
}

TEST(WrapSurface, APathThatOnlyTouchesJoinsTheStraightLineContinuously) {
  const double R = 0.02;
  for (const WrapObject& o : {cylinder(R), sphere(R), ellipsoid(0.03, R, 0.025)}) {
    // A segment at height y above the centre, along x: it touches at y = R
    // (for the ellipsoid, whose y semi-axis is R too).
    double last_gap = 1.0;
    for (double dy : {1e-3, 1e-4, 1e-5, 1e-6}) {
      const V P(-0.06, R - dy, 0), S(0.06, R - dy, 0);
      const SurfaceWrap w = wrapOverSurface(o, P, S);
      ASSERT_TRUE(w.wrapped);
      const double gap = w.length_m - (S - P).norm();
      EXPECT_GT(gap, 0.0);
      EXPECT_LT(gap, last_gap);
      last_gap = gap;
    }
    EXPECT_LT(last_gap, 1e-9);
    const V P(-0.06, R + 1e-9, 0), S(0.06, R + 1e-9, 0);
    EXPECT_FALSE(wrapOverSurface(o, P, S).wrapped);
  }
}

TEST(WrapSurface, TheArcsPointsLieOnTheSurfaceAndTheirChordsSumToTheArc) {
  const V P(-0.07, 0.012, 0.02), S(0.05, -0.01, -0.015);
  for (const WrapObject& o : {cylinder(0.02, WrapQuadrant::kAll, 0.3), sphere(0.025),
                              ellipsoid(0.035, 0.02, 0.02)}) {
    const SurfaceWrap w = wrapOverSurface(o, P, S);
    ASSERT_TRUE(w.wrapped);
    double last_error = 1.0;
    for (int n : {20, 80, 320}) {
      const std::vector<V> arc = surfaceArc(o, P, S, n);
      ASSERT_EQ(static_cast<int>(arc.size()), n);
      EXPECT_NEAR((arc.front() - w.t1).norm(), 0.0, 1e-15);
      EXPECT_NEAR((arc.back() - w.t2).norm(), 0.0, 1e-15);
      double chords = 0;
      for (std::size_t k = 1; k < arc.size(); ++k) chords += (arc[k] - arc[k - 1]).norm();
      const double error = w.arc_m - chords;
      EXPECT_GT(error, 0.0);                // chords cut the corners
      EXPECT_LT(error, last_error / 10.0);  // quadratically: 16 times per doubling twice
      last_error = error;
    }
  }
}

}  // namespace
}  // namespace ehtm
