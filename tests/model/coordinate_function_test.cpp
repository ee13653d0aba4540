// OpenSim's functions of a coordinate (model/coordinate_function.h) against
// what fixes them: SIMM's spline reproduces a cubic (a parabola on three
// knots), the natural spline has no curvature at its ends and reproduces a
// line, every spline interpolates its knots with a continuous slope, each
// derivative is the central difference of its value, the extrapolation
// follows the end slope, and bad knots are input errors naming them.

#include "model/coordinate_function.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/input_error.h"

namespace ehtm {
namespace {

using F = CoordinateFunction;

const std::vector<double> kX{-1.2, -0.7, 0.1, 0.35, 1.0, 1.9};  // uneven knots

std::vector<double> sampled(const std::function<double(double)>& g,
                            const std::vector<double>& x) {
  std::vector<double> y;
  for (double v : x) y.push_back(g(v));
  return y;
}

double cubic(double x) {
  return 0.3 - 1.1 * x + 0.8 * x * x - 0.45 * x * x * x;
}
double cubicSlope(double x) {
  return -1.1 + 1.6 * x - 1.35 * x * x;
}

void expectDerivativeIsTheCentralDifference(const F& f, double from, double to) {
  const double h = 1e-6;
  for (double x = from; x <= to; x += 0.0371) {
    EXPECT_NEAR(f.derivative(x), (f.value(x + h) - f.value(x - h)) / (2 * h), 1e-7) << x;
    EXPECT_NEAR(f.secondDerivative(x),
                (f.derivative(x + h) - f.derivative(x - h)) / (2 * h), 1e-6)
        << x;
  }
}

TEST(CoordinateFunction, SimmSplineReproducesACubic) {
  const F f = F::simmSpline(kX, sampled(cubic, kX), "test");
  for (double x = -1.2; x <= 1.9; x += 0.013) {
    EXPECT_NEAR(f.value(x), cubic(x), 1e-12) << x;
    EXPECT_NEAR(f.derivative(x), cubicSlope(x), 1e-11) << x;
  }
  // Beyond the knots it continues along the end slope.
  EXPECT_NEAR(f.value(2.4), cubic(1.9) + 0.5 * cubicSlope(1.9), 1e-11);
  EXPECT_NEAR(f.derivative(-3), cubicSlope(-1.2), 1e-11);
}

TEST(CoordinateFunction, SimmSplineOnThreeKnotsIsTheParabolaAndOnTwoTheLine) {
  const auto parabola = [](double x) { return 2 - x + 0.7 * x * x; };
  const std::vector<double> x3{0.0, 0.4, 1.5};
  const F f3 = F::simmSpline(x3, sampled(parabola, x3), "test");
  for (double x = 0; x <= 1.5; x += 0.05) EXPECT_NEAR(f3.value(x), parabola(x), 1e-13);
  const F f2 = F::simmSpline({1, 3}, {2, 6}, "test");
  EXPECT_DOUBLE_EQ(f2.value(2), 4);
  EXPECT_DOUBLE_EQ(f2.derivative(2.5), 2);
}

TEST(CoordinateFunction, NaturalSplineHasNoEndCurvatureAndReproducesALine) {
  // On (0, 0), (1, 1), (2, 0) the natural spline is 1.5 x - 0.5 x^3 on
  // [0, 1] (s''(0) = 0, s(1) = 1, s'(1) = 0 by symmetry), mirrored on [1, 2].
  const F f = F::naturalCubicSpline({0, 1, 2}, {0, 1, 0}, "test");
  for (double x = 0; x <= 1; x += 0.05) {
    EXPECT_NEAR(f.value(x), 1.5 * x - 0.5 * x * x * x, 1e-15) << x;
    EXPECT_NEAR(f.value(2 - x), f.value(x), 1e-15) << x;
  }
  EXPECT_NEAR(f.derivative(1), 0, 1e-15);
  const F line =
      F::naturalCubicSpline(kX, sampled([](double x) { return 3 * x - 1; }, kX), "test");
  for (double x = -2; x <= 3; x += 0.1) EXPECT_NEAR(line.value(x), 3 * x - 1, 1e-13);
}

TEST(CoordinateFunction, SplinesInterpolateTheirKnotsWithAContinuousSlope) {
  const std::vector<double> y = sampled([](double x) { return std::exp(x) - x * x; }, kX);
  for (const F& f :
       {F::naturalCubicSpline(kX, y, "test"), F::simmSpline(kX, y, "test")}) {
    for (std::size_t i = 0; i < kX.size(); ++i) EXPECT_NEAR(f.value(kX[i]), y[i], 1e-14);
    for (std::size_t i = 1; i + 1 < kX.size(); ++i) {
      EXPECT_NEAR(f.derivative(kX[i] - 1e-12), f.derivative(kX[i] + 1e-12), 1e-9);
    }
    expectDerivativeIsTheCentralDifference(f, -1.5, 2.3);
  }
}

TEST(CoordinateFunction, PiecewiseLinearLinesAndMultipliers) {
  const F p = F::piecewiseLinear({0, 1, 3}, {0, 2, 1}, "test");
  EXPECT_DOUBLE_EQ(p.value(0.5), 1);
  EXPECT_DOUBLE_EQ(p.value(2), 1.5);
  EXPECT_DOUBLE_EQ(p.derivative(2), -0.5);
  EXPECT_DOUBLE_EQ(p.value(-1), -2);  // the first segment's slope continued
  EXPECT_DOUBLE_EQ(p.value(5), 0);    // the last segment's
  expectDerivativeIsTheCentralDifference(p, -0.9, 3.5);
  EXPECT_DOUBLE_EQ(F::constant(0.25).value(7), 0.25);
  EXPECT_DOUBLE_EQ(F::constant(0.25).derivative(7), 0);
  EXPECT_DOUBLE_EQ(F::linear(-2, 1).value(3), -5);
  const F m = F::multiplier(F::simmSpline(kX, sampled(cubic, kX), "test"), -0.5);
  EXPECT_EQ(m.kind(), F::Kind::kMultiplier);
  EXPECT_NEAR(m.value(0.3), -0.5 * cubic(0.3), 1e-12);
  EXPECT_NEAR(m.derivative(0.3), -0.5 * cubicSlope(0.3), 1e-11);
  expectDerivativeIsTheCentralDifference(m, -1.5, 2.3);
}

TEST(CoordinateFunction, BadKnotsAreInputErrorsNamingThem) {
  const auto message = [](const std::function<void()>& make) {
    try {
      make();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] {
              F::simmSpline({1}, {2}, "r_knee: tx");
            }).find("r_knee: tx: 1 point(s); a function needs at least 2"),
            std::string::npos);
  EXPECT_NE(message([] {
              F::naturalCubicSpline({0, 1}, {0}, "f");
            }).find("2 x values but 1"),
            std::string::npos);
  EXPECT_NE(message([] {
              F::piecewiseLinear({0, 2, 1}, {0, 1, 2}, "f");
            }).find("x values must increase, got 1 after 2"),
            std::string::npos);
  EXPECT_NE(message([] {
              F::simmSpline({0, NAN}, {0, 1}, "f");
            }).find("point 2"),
            std::string::npos);
}

}  // namespace
}  // namespace ehtm
