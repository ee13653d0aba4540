// lib/ode alone: the Rosenbrock-W method on problems with known solutions.
// A stiff linear system (eigenvalues -1, -100 and -1e4 1/s), its order under
// fixed steps with the exact and with a wrong matrix (a W-method keeps its
// order for any matrix), the global error's proportionality to the accuracy,
// and steps that end exactly at the end time asked for.

#include "ode/rosenbrock_w.h"

#include "ode_test_problems.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace ehtm {
namespace {

using test::maxError;
using test::Prothero;
using test::StiffLinear;

// The Rosenbrock-W method with options o from t = 0 to t_end (test::integrate).
Eigen::VectorXd integrate(
    OdeRightHandSide& rhs, const RosenbrockWOptions& o, Eigen::VectorXd y, double t_end,
    OdeCounts* counts,
    const std::function<void(double t, const Eigen::VectorXd& y)>& on_step = {}) {
  RosenbrockW method(static_cast<int>(y.size()), o);
  y = test::integrate(rhs, method, y, t_end, on_step);
  if (counts) *counts = method.counts();
  return y;
}

TEST(RosenbrockW, SolvesAStiffLinearSystemWithStepsThatFollowTheSlowMode) {
  StiffLinear rhs;
  const Eigen::Vector3d y0(1.0, -2.0, 0.5);
  RosenbrockWOptions o;
  o.accuracy = 1e-6;
  OdeCounts counts;
  const Eigen::VectorXd y = integrate(rhs, o, y0, 2.0, &counts);
  EXPECT_LT(maxError(y, rhs.exact(2.0, y0)), 1e-5);
  // An explicit method is stable only for h < about 3/1e4 s: over 6,000
  // steps for these 2 s. The L-stable method follows the slow modes.
  EXPECT_LT(counts.steps, 300);
  EXPECT_GT(counts.steps, 5);
}

// Order 3 under fixed steps: halving h divides the error by about 8, with
// the exact matrix and with half of it (the W-method's order conditions
// hold for any matrix).
TEST(RosenbrockW, ConvergesAtOrderThreeForTheExactAndForAWrongMatrix) {
  for (double factor : {1.0, 0.5}) {
    Prothero rhs(-10.0, factor);
    double previous = 0;
    for (double h : {0.04, 0.02, 0.01, 0.005}) {
      RosenbrockWOptions o;
      o.fixed_step_s = h;
      Eigen::VectorXd y0(1);
      y0[0] = 2.0;
      const double e =
          std::fabs(integrate(rhs, o, y0, 1.0, nullptr)[0] - rhs.exact(1.0, 2.0));
      if (previous > 0) {
        const double order = std::log2(previous / e);
        EXPECT_GT(order, 2.7) << "matrix factor " << factor << ", h " << h;
        EXPECT_LT(order, 3.4) << "matrix factor " << factor << ", h " << h;
      }
      previous = e;
    }
  }
}

// With the local error held to the accuracy per step by an order-2 estimate
// (steps ~ accuracy^(1/3)) and a method of order 3, the global error is
// about proportional to the accuracy: dividing it by 8 divides the largest
// error along the solution by about 8 (the steps by 2: the method's order).
TEST(RosenbrockW, TheErrorFollowsTheAccuracyAtTheMethodsOrder) {
  Prothero rhs(-1.0, 1.0);
  double previous = 0;
  long previous_steps = 0;
  for (double accuracy : {1e-4, 1.25e-5, 1.5625e-6}) {
    RosenbrockWOptions o;
    o.accuracy = accuracy;
    Eigen::VectorXd y0(1);
    y0[0] = 2.0;
    double worst = 0;
    OdeCounts counts;
    integrate(rhs, o, y0, 3.0, &counts, [&](double t, const Eigen::VectorXd& y) {
      worst = std::max(worst, std::fabs(y[0] - rhs.exact(t, 2.0)));
    });
    EXPECT_LT(worst, 10 * accuracy);
    if (previous > 0) {
      EXPECT_GT(previous / worst, 3.0) << "accuracy " << accuracy;
      EXPECT_LT(previous / worst, 20.0) << "accuracy " << accuracy;
      const double step_ratio = double(counts.steps) / previous_steps;
      EXPECT_GT(step_ratio, 1.5) << "accuracy " << accuracy;
      EXPECT_LT(step_ratio, 2.7) << "accuracy " << accuracy;
    }
    previous = worst;
    previous_steps = counts.steps;
  }
}

TEST(RosenbrockW, FailsWithAStepFailureWhereTheRightHandSideCannotBeEvaluated) {
  RosenbrockW method(1, RosenbrockWOptions{});
  test::expectStepFailureBeforeTheUnevaluableTime(method, 1e-4);
}

}  // namespace
}  // namespace ehtm
