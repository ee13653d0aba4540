#include "arm/cylinder_wrap.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace ehtm
