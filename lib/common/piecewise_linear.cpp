#include "common/piecewise_linear.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/input_error.h"

namespace ehtm {

PiecewiseLinear::PiecewiseLinear(std::vector<Point> points, const std::string& context)
    : points_(std::move(points)) {
  if (points_.empty()) throw InputError(context + ": a curve needs at least one point");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Point& p = points_[i];
    if (!std::isfinite(p.t) || !std::isfinite(p.value)) {
      throw InputError(context + ": point " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && p.t < points_[i - 1].t) {
      throw InputError(context + ": times must not decrease (point " + std::to_string(i) +
                       " at t = " + formatNumber(p.t) +
                       " s follows t = " + formatNumber(points_[i - 1].t) + " s)");
    }
    if (i > 1 && p.t == points_[i - 2].t) {
      throw InputError(context + ": more than two points at t = " + formatNumber(p.t) +
                       " s");
    }
  }
}

PiecewiseLinear PiecewiseLinear::constant(double value) {
  return PiecewiseLinear({{0.0, value}}, "constant curve");
}

PiecewiseLinear PiecewiseLinear::parse(const std::string& text,
                                       const std::string& context) {
  std::vector<Point> points;
  std::stringstream all(text);
  std::string pair;
  while (std::getline(all, pair, ',')) {
    const auto colon = pair.find(':');
    std::size_t used_t = 0, used_v = 0;
    Point p{};
    bool ok = colon != std::string::npos;
    if (ok) {
      try {
        const std::string t_text = pair.substr(0, colon);
        const std::string v_text = pair.substr(colon + 1);
        p.t = std::stod(t_text, &used_t);
        p.value = std::stod(v_text, &used_v);
        ok = used_t == t_text.size() && used_v == v_text.size();
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) {
      throw InputError(context + ": '" + pair +
                       "' is not a time:value pair (expected e.g. "
                       "\"0:0,0.1:1\")");
    }
    points.push_back(p);
  }
  return PiecewiseLinear(std::move(points), context);
}

int PiecewiseLinear::pieceAt(double t_active) const {
  const auto after = std::upper_bound(points_.begin(), points_.end(), t_active,
                                      [](double t, const Point& p) { return t < p.t; });
  return static_cast<int>(after - points_.begin()) - 1;
}

double PiecewiseLinear::valueOnPiece(double t_active, double t) const {
  const int i = pieceAt(t_active);
  const int last = static_cast<int>(points_.size()) - 1;
  if (i < 0) return points_.front().value;
  if (i >= last) return points_.back().value;
  const Point& a = points_[i];
  const Point& b = points_[i + 1];
  return a.value + (b.value - a.value) * (t - a.t) / (b.t - a.t);
}

double PiecewiseLinear::slopeOnPiece(double t_active, double /*t*/) const {
  const int i = pieceAt(t_active);
  const int last = static_cast<int>(points_.size()) - 1;
  if (i < 0 || i >= last) return 0.0;
  const Point& a = points_[i];
  const Point& b = points_[i + 1];
  return (b.value - a.value) / (b.t - a.t);
}

std::vector<double> PiecewiseLinear::breakpoints() const {
  std::vector<double> times;
  for (const Point& p : points_) {
    if (times.empty() || times.back() != p.t) times.push_back(p.t);
  }
  return times;
}

double PiecewiseLinear::minValue() const {
  return std::min_element(
             points_.begin(), points_.end(),
             [](const Point& a, const Point& b) { return a.value < b.value; })
      ->value;
}

double PiecewiseLinear::maxValue() const {
  return std::max_element(
             points_.begin(), points_.end(),
             [](const Point& a, const Point& b) { return a.value < b.value; })
      ->value;
}

}  // namespace ehtm
