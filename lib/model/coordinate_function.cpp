#include "model/coordinate_function.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"

namespace ehtm {

namespace {

/// Solves the tridiagonal system lower[i] s[i-1] + diag[i] s[i] + upper[i]
/// s[i+1] = rhs[i] (Thomas' algorithm; the spline systems are diagonally
/// dominant in their interior).
std::vector<double> tridiagonal(std::vector<double> lower, std::vector<double> diag,
                                std::vector<double> upper, std::vector<double> rhs) {
  const std::size_t n = diag.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  std::vector<double> s(n);
  s[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) s[k] = (rhs[k] - upper[k] * s[k + 1]) / diag[k];
  return s;
}

/// The third divided difference of (x, y) over the knots from i to i + 3.
double thirdDividedDifference(const std::vector<double>& x, const std::vector<double>& y,
                              std::size_t i) {
  const auto first = [&](std::size_t k) { return (y[k + 1] - y[k]) / (x[k + 1] - x[k]); };
  const auto second = [&](std::size_t k) {
    return (first(k + 1) - first(k)) / (x[k + 2] - x[k]);
  };
  return (second(i + 1) - second(i)) / (x[i + 3] - x[i]);
}

}  // namespace

CoordinateFunction CoordinateFunction::constant(double value) {
  CoordinateFunction f;
  f.kind_ = Kind::kConstant;
  f.a_ = value;
  return f;
}

CoordinateFunction CoordinateFunction::linear(double slope, double intercept) {
  CoordinateFunction f;
  f.kind_ = Kind::kLinear;
  f.a_ = slope;
  f.b0_ = intercept;
  return f;
}

CoordinateFunction CoordinateFunction::multiplier(CoordinateFunction inner,
                                                  double scale) {
  CoordinateFunction f;
  f.kind_ = Kind::kMultiplier;
  f.a_ = scale;
  f.inner_ = std::make_shared<const CoordinateFunction>(std::move(inner));
  return f;
}

CoordinateFunction CoordinateFunction::piecewiseLinear(std::vector<double> x,
                                                       std::vector<double> y,
                                                       const std::string& context) {
  return knots(Kind::kPiecewiseLinear, std::move(x), std::move(y), context);
}

CoordinateFunction CoordinateFunction::naturalCubicSpline(std::vector<double> x,
                                                          std::vector<double> y,
                                                          const std::string& context) {
  return knots(Kind::kNaturalCubicSpline, std::move(x), std::move(y), context);
}

CoordinateFunction CoordinateFunction::simmSpline(std::vector<double> x,
                                                  std::vector<double> y,
                                                  const std::string& context) {
  return knots(Kind::kSimmSpline, std::move(x), std::move(y), context);
}

CoordinateFunction CoordinateFunction::knots(Kind kind, std::vector<double> x,
                                             std::vector<double> y,
                                             const std::string& context) {
  if (x.size() != y.size()) {
    throw InputError(context + ": " + std::to_string(x.size()) + " x values but " +
                     std::to_string(y.size()) + " y values");
  }
  if (x.size() < 2) {
    throw InputError(context + ": " + std::to_string(x.size()) +
                     " point(s); a function needs at least 2");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw InputError(context + ": point " + std::to_string(i + 1) + " (" +
                       formatNumber(x[i]) + ", " + formatNumber(y[i]) +
                       ") is not a pair of finite numbers");
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      throw InputError(context + ": x values must increase, got " + formatNumber(x[i]) +
                       " after " + formatNumber(x[i - 1]));
    }
  }
  CoordinateFunction f;
  f.kind_ = kind;
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), slope(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    slope[i] = (y[i + 1] - y[i]) / h[i];
  }
  // sigma_i = s''(x_i) / 6 at each knot; lines have none.
  std::vector<double> sigma(n, 0.0);
  if (kind != Kind::kPiecewiseLinear && n > 2) {
    std::vector<double> lower(n, 0.0), diag(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      lower[i] = h[i - 1];
      diag[i] = 2 * (h[i - 1] + h[i]);
      upper[i] = h[i];
      rhs[i] = slope[i] - slope[i - 1];
    }
    if (kind == Kind::kSimmSpline) {
      // The third derivative at each end is that of the cubic through the
      // four knots there (6 sigma' = s''' = 6 times the third divided
      // difference); with three knots, zero (a parabola).
      const double start = n > 3 ? thirdDividedDifference(x, y, 0) : 0.0;
      const double end = n > 3 ? thirdDividedDifference(x, y, n - 4) : 0.0;
      diag[0] = -h[0];
      upper[0] = h[0];
      rhs[0] = h[0] * h[0] * start;
      lower[n - 1] = h[n - 2];
      diag[n - 1] = -h[n - 2];
      rhs[n - 1] = -h[n - 2] * h[n - 2] * end;
    }
    sigma = tridiagonal(lower, diag, upper, rhs);
  }
  f.b_.resize(n);
  f.c_.resize(n);
  f.d_.resize(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    f.b_[i] = slope[i] - h[i] * (sigma[i + 1] + 2 * sigma[i]);
    f.c_[i] = 3 * sigma[i];
    f.d_[i] = (sigma[i + 1] - sigma[i]) / h[i];
  }
  // The last knot's slope, for extrapolating beyond it.
  f.b_[n - 1] = slope[n - 2] + h[n - 2] * (2 * sigma[n - 1] + sigma[n - 2]);
  f.x_ = std::move(x);
  f.y_ = std::move(y);
  return f;
}

std::size_t CoordinateFunction::interval(double x) const {
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const std::size_t i =
      it == x_.begin() ? 0 : static_cast<std::size_t>(it - x_.begin()) - 1;
  return std::min(i, x_.size() - 2);
}

double CoordinateFunction::value(double x) const {
  switch (kind_) {
    case Kind::kConstant:
      return a_;
    case Kind::kLinear:
      return a_ * x + b0_;
    case Kind::kMultiplier:
      return a_ * inner_->value(x);
    default:
      break;
  }
  if (x < x_.front()) return y_.front() + (x - x_.front()) * b_.front();
  if (x > x_.back()) return y_.back() + (x - x_.back()) * b_.back();
  const std::size_t i = interval(x);
  const double dx = x - x_[i];
  return y_[i] + dx * (b_[i] + dx * (c_[i] + dx * d_[i]));
}

double CoordinateFunction::derivative(double x) const {
  switch (kind_) {
    case Kind::kConstant:
      return 0.0;
    case Kind::kLinear:
      return a_;
    case Kind::kMultiplier:
      return a_ * inner_->derivative(x);
    default:
      break;
  }
  if (x < x_.front()) return b_.front();
  if (x > x_.back()) return b_.back();
  const std::size_t i = interval(x);
  const double dx = x - x_[i];
  return b_[i] + dx * (2 * c_[i] + 3 * dx * d_[i]);
}

double CoordinateFunction::secondDerivative(double x) const {
  switch (kind_) {
    case Kind::kConstant:
    case Kind::kLinear:
      return 0.0;
    case Kind::kMultiplier:
      return a_ * inner_->secondDerivative(x);
    default:
      break;
  }
  if (x < x_.front() || x > x_.back()) return 0.0;  // the linear continuations
  const std::size_t i = interval(x);
  return 2 * c_[i] + 6 * d_[i] * (x - x_[i]);
}

}  // namespace ehtm
