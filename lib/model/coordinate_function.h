#pragma once
// A function of one coordinate, as OpenSim models use them for the
// transforms of a custom joint and the locations of moving path points:
// a constant, a line, a piecewise-linear function, a natural cubic spline,
// SIMM's cubic spline, or another function scaled. Pure maths, no Simbody.
//
// The splines are cubic between the knots x_0 < ... < x_{n-1}:
//   s(x) = y_i + b_i dx + c_i dx^2 + d_i dx^3,   dx = x - x_i,
// with the second derivatives solved from the tridiagonal system of C2
// continuity. They differ at the ends: the natural spline has s'' = 0 there;
// SIMM's spline (Forsythe, Malcolm and Moler's) matches the third derivative
// of the cubic through the first four (last four) knots, so it reproduces a
// cubic exactly (a parabola with three knots, a line with two). Outside
// [x_0, x_{n-1}] every kind but the constant and the line continues along
// its end slope, as OpenSim's do.

#include <memory>
#include <string>
#include <vector>

namespace ehtm {

class CoordinateFunction {
 public:
  enum class Kind {
    kConstant,
    kLinear,
    kPiecewiseLinear,
    kNaturalCubicSpline,
    kSimmSpline,
    kMultiplier
  };

  static CoordinateFunction constant(double value);
  static CoordinateFunction linear(double slope, double intercept);
  /// The knots (at least two, x increasing, all finite); InputError naming
  /// `context` otherwise.
  static CoordinateFunction piecewiseLinear(std::vector<double> x, std::vector<double> y,
                                            const std::string& context);
  static CoordinateFunction naturalCubicSpline(std::vector<double> x,
                                               std::vector<double> y,
                                               const std::string& context);
  static CoordinateFunction simmSpline(std::vector<double> x, std::vector<double> y,
                                       const std::string& context);
  /// scale * f(x).
  static CoordinateFunction multiplier(CoordinateFunction f, double scale);

  Kind kind() const { return kind_; }
  double value(double x) const;
  /// d value / dx.
  double derivative(double x) const;
  /// d^2 value / dx^2 (0 on the linear continuations outside the knots).
  double secondDerivative(double x) const;

 private:
  CoordinateFunction() = default;
  static CoordinateFunction knots(Kind kind, std::vector<double> x, std::vector<double> y,
                                  const std::string& context);
  /// The interval of x (clamped to the first and last).
  std::size_t interval(double x) const;

  Kind kind_{Kind::kConstant};
  double a_{0}, b0_{0};  ///< constant: a_; line: a_ x + b0_; multiplier: scale a_
  std::vector<double> x_, y_, b_, c_, d_;  ///< knots and each interval's coefficients
  std::shared_ptr<const CoordinateFunction> inner_;  ///< the multiplier's function
};

}  // namespace ehtm
