#include "arm/cylinder_wrap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ehtm {
namespace {

WrapCylinder unitCylinder(WrapSense sense = WrapSense::kShorter) {
  return {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0.02, sense};
}

TEST(CylinderWrap, ClearSegmentIsStraight) {
  const Eigen::Vector3d P(-0.1, 0.05, 0), S(0.1, 0.05, 0.01);
  const WrappedSegment w = wrapSegment(unitCylinder(), P, S);
  EXPECT_FALSE(w.wrapped);
  EXPECT_DOUBLE_EQ(w.length_m, (S - P).norm());
}

TEST(CylinderWrap, DiametricSegmentHasTheClosedFormGeodesic) {
  const double D = 0.1, R = 0.02, h = 0.03;
  const WrappedSegment w =
      wrapSegment(unitCylinder(), Eigen::Vector3d(-D, 0, 0), Eigen::Vector3d(D, 0, h));
  ASSERT_TRUE(w.wrapped);
  // Two tangents of sqrt(D^2 - R^2) and an arc of pi - 2 acos(R/D), unrolled
  // into one straight line rising h.
  const double l2d = 2 * std::sqrt(D * D - R * R) + R * (M_PI - 2 * std::acos(R / D));
  EXPECT_NEAR(w.length_m, std::sqrt(l2d * l2d + h * h), 1e-15);
}

TEST(CylinderWrap, EndDirectionsAreTheLengthGradients) {
  for (WrapSense sense :
       {WrapSense::kShorter, WrapSense::kPositive, WrapSense::kNegative}) {
    const WrapCylinder c = unitCylinder(sense);
    const Eigen::Vector3d P(-0.08, -0.01, 0.004), S(0.06, 0.015, -0.01);
    const WrappedSegment w = wrapSegment(c, P, S);
    ASSERT_TRUE(w.wrapped);
    const double h = 1e-7;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
      const double dS =
          (wrapSegment(c, P, S + e).length_m - wrapSegment(c, P, S - e).length_m) /
          (2 * h);
      const double dP =
          (wrapSegment(c, P + e, S).length_m - wrapSegment(c, P - e, S).length_m) /
          (2 * h);
      EXPECT_NEAR(dS, w.u_end[k], 1e-7);
      EXPECT_NEAR(dP, -w.u_start[k], 1e-7);
    }
  }
}

TEST(CylinderWrap, LengthIsContinuousWhereTheWrapBegins) {
  // S moves until the segment just touches the circle (tangent at y = R).
  const WrapCylinder c = unitCylinder();
  const Eigen::Vector3d P(-0.1, 0.02, 0);
  for (double eps : {1e-4, 1e-6, 1e-8}) {
    const Eigen::Vector3d S_in(0.1, 0.02 - eps, 0), S_out(0.1, 0.02 + eps, 0);
    const WrappedSegment in = wrapSegment(c, P, S_in), out = wrapSegment(c, P, S_out);
    EXPECT_TRUE(in.wrapped);
    EXPECT_FALSE(out.wrapped);
    EXPECT_NEAR(in.length_m, out.length_m, 2 * eps);
  }
}

TEST(CylinderWrap, FixedSenseKeepsItsSideWhereTheShorterWayFlips) {
  // P and S nearly opposite, S slightly past the point where the shorter way
  // changes side: the positive sense keeps going the long way round.
  const Eigen::Vector3d P(-0.1, 0.0, 0), S(0.1, -0.001, 0);
  const WrappedSegment pos = wrapSegment(unitCylinder(WrapSense::kPositive), P, S);
  const WrappedSegment neg = wrapSegment(unitCylinder(WrapSense::kNegative), P, S);
  const WrappedSegment shorter = wrapSegment(unitCylinder(), P, S);
  EXPECT_NEAR(shorter.length_m, std::min(pos.length_m, neg.length_m), 1e-15);
  EXPECT_GT(std::fabs(pos.length_m - neg.length_m), 1e-5);
}

// The drawn geodesic: its tangent points lie on the surface with the
// straight parts tangent there, its arc points on the surface, and its
// chords sum to the geodesic's length, the gap shrinking as the square of
// the number of arc chords (n - 1 for n arc points).
TEST(CylinderWrap, PolylineIsTheGeodesicDrawn) {
  for (WrapSense sense :
       {WrapSense::kShorter, WrapSense::kPositive, WrapSense::kNegative}) {
    const WrapCylinder c = unitCylinder(sense);
    const Eigen::Vector3d P(-0.08, -0.01, 0.004), S(0.06, 0.015, -0.01);
    const double L = wrapSegment(c, P, S).length_m;
    double previous_gap = 0;
    for (int n : {8, 16, 32}) {
      const std::vector<Eigen::Vector3d> line = wrapPolyline(c, P, S, n);
      ASSERT_EQ(line.size(), static_cast<std::size_t>(n + 2));
      EXPECT_EQ(line.front(), P);
      EXPECT_EQ(line.back(), S);
      double sum = 0;
      for (std::size_t k = 1; k < line.size(); ++k) sum += (line[k] - line[k - 1]).norm();
      for (std::size_t k = 1; k + 1 < line.size(); ++k) {
        EXPECT_NEAR(Eigen::Vector2d(line[k].x(), line[k].y()).norm(), c.radius_m, 1e-15);
      }
      const auto radial = [](const Eigen::Vector3d& T) {
        return Eigen::Vector3d(T.x(), T.y(), 0).normalized();
      };
      EXPECT_NEAR((line[1] - P).normalized().dot(radial(line[1])), 0, 1e-12);
      EXPECT_NEAR((S - line[n]).normalized().dot(radial(line[n])), 0, 1e-12);
      const double gap = L - sum;
      EXPECT_GE(gap, 0);
      if (previous_gap > 0) {
        const double chords = n - 1, before = n / 2 - 1;
        EXPECT_NEAR(previous_gap / gap, chords * chords / (before * before), 1e-3);
      }
      previous_gap = gap;
    }
  }
}

TEST(CylinderWrap, PolylineOfAClearSegmentIsItsEnds) {
  const Eigen::Vector3d P(-0.1, 0.05, 0), S(0.1, 0.05, 0.01);
  const std::vector<Eigen::Vector3d> line = wrapPolyline(unitCylinder(), P, S, 8);
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[0], P);
  EXPECT_EQ(line[1], S);
}

}  // namespace
}  // namespace ehtm
