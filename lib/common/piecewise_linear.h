#pragma once
// A piecewise-linear function of time given by points (t_i, v_i) with
// non-decreasing t_i; two points at one time make a step (the function is
// right-continuous there). Constant before the first and after the last point.
//
// For integration across kinks and steps, a curve is evaluated "on the piece
// in force at t_active": the piece that holds just after t_active, extended
// linearly to t. A simulation keeps t_active at the last breakpoint passed
// (updated by a scheduled event), so that no integrator stage ever sees a
// value from the far side of a breakpoint.

#include <string>
#include <vector>

namespace ehtm {

class PiecewiseLinear {
 public:
  struct Point {
    double t;
    double value;
  };

  /// Validates: at least one point, finite numbers, t non-decreasing, at most
  /// two points at one time. InputError names `context`.
  PiecewiseLinear(std::vector<Point> points, const std::string& context);

  static PiecewiseLinear constant(double value);

  /// Parses "t:v,t:v,...", e.g. "0:0,0.1:0,0.1:1,1.1:1" (a step at 0.1).
  static PiecewiseLinear parse(const std::string& text, const std::string& context);

  double value(double t) const { return valueOnPiece(t, t); }
  double slope(double t) const { return slopeOnPiece(t, t); }
  double valueOnPiece(double t_active, double t) const;
  double slopeOnPiece(double t_active, double t) const;

  /// Times at which the value or the slope may change.
  std::vector<double> breakpoints() const;
  double minValue() const;
  double maxValue() const;
  const std::vector<Point>& points() const { return points_; }

 private:
  int pieceAt(double t_active) const;  // -1 before the first point
  std::vector<Point> points_;
};

}  // namespace ehtm
