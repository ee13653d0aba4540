#include "ode/ode_method.h"

#include <algorithm>
#include <cmath>

namespace ehtm {

void OdeRightHandSide::jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                                Eigen::MatrixXd&) {
  throw std::logic_error("this right-hand side gives no Jacobian");
}

PlannedStep planStep(const OdeOptions& options, double proposed, double t, double t_end,
                     bool unevaluable) {
  const bool fixed = options.fixed_step_s > 0;
  double h = fixed ? options.fixed_step_s : proposed;
  if (options.max_step_s > 0) h = std::min(h, options.max_step_s);
  const double remaining = t_end - t;
  bool last = false;
  // A fixed step that would leave a remainder of rounding size (t summed step
  // by step misses a breakpoint by a few ulps) takes that remainder along.
  if (h >= remaining * (1 - 1e-12) || (fixed && remaining - h <= 1e-9 * h) ||
      (!fixed && 1.1 * h >= remaining)) {
    h = remaining;
    last = true;
  } else if (!fixed && 2 * h > remaining) {
    h = remaining / 2;
  }
  if (!(h > 1e-12 * std::max(1.0, std::fabs(t)))) {
    throw StepFailure(unevaluable
                          ? "the derivatives are no longer finite just after this time "
                            "(the step fell below 1e-12 s)"
                          : "the step fell below 1e-12 s to meet the accuracy");
  }
  return {h, last};
}

void requireEvaluatedFixedStep(const OdeOptions& options, bool evaluated) {
  if (options.fixed_step_s > 0 && !evaluated)
    throw StepFailure("the right-hand side could not be evaluated in a fixed step");
}

double errorNorm(double accuracy, const Eigen::VectorXd& y, const Eigen::VectorXd& y_new,
                 const Eigen::VectorXd& e) {
  double err = 0;
  for (int c = 0; c < y.size(); ++c) {
    const double scale = accuracy * std::max({1.0, std::fabs(y[c]), std::fabs(y_new[c])});
    err = std::max(err, std::fabs(e[c]) / scale);
  }
  if (!y_new.allFinite() || !std::isfinite(err)) return std::nan("");
  return err;
}

double stepFactor(double err, int error_order, double largest) {
  if (!(err > 0)) return largest;
  return std::clamp(0.9 * std::pow(err, -1.0 / (error_order + 1)), 0.2, largest);
}

}  // namespace ehtm
