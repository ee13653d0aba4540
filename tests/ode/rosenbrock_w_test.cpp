// lib/ode alone: the Rosenbrock-W method on problems with known solutions.
// A stiff linear system (eigenvalues -1, -100 and -1e4 1/s), its order under
// fixed steps with the exact and with a wrong matrix (a W-method keeps its
// order for any matrix), the global error's proportionality to the accuracy,
// and steps that end exactly at the end time asked for.

#include "ode/rosenbrock_w.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace ehtm {
namespace {

// y' = M y, M = V diag(-1, -100, -1e4) V^-1: y(t) = V exp(D t) V^-1 y0.
class StiffLinear : public OdeRightHandSide {
 public:
  StiffLinear() {
    V_ << 1, 1, 0, 0, 1, 1, 1, 0, 1;
    D_ << -1, -100, -1e4;
    M_ = V_ * D_.asDiagonal() * V_.inverse();
  }
  bool derivative(double, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    ++evaluations;
    ydot = M_ * y;
    return true;
  }
  void jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                Eigen::MatrixXd& A) override {
    A = M_;
  }
  Eigen::VectorXd exact(double t, const Eigen::VectorXd& y0) const {
    const Eigen::Vector3d e = (D_ * t).array().exp();
    return V_ * e.asDiagonal() * V_.inverse() * y0;
  }
  long evaluations{};

 private:
  Eigen::Matrix3d V_, M_;
  Eigen::Vector3d D_;
};

// y' = lambda (y - cos t) - sin t, y(t) = cos t + exp(lambda t) (y0 - 1): stiff
// for lambda << 0, non-autonomous, with the matrix `matrix_factor` times the
// exact df/dy.
class Prothero : public OdeRightHandSide {
 public:
  Prothero(double lambda, double matrix_factor)
      : lambda_(lambda), factor_(matrix_factor) {}
  bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    ydot[0] = lambda_ * (y[0] - std::cos(t)) - std::sin(t);
    return true;
  }
  void jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                Eigen::MatrixXd& A) override {
    A(0, 0) = factor_ * lambda_;
  }
  double exact(double t, double y0) const {
    return std::cos(t) + std::exp(lambda_ * t) * (y0 - 1);
  }

 private:
  double lambda_, factor_;
};

// Integrates from t = 0 to t_end, handing each step's end to `on_step`;
// returns y(t_end).
Eigen::VectorXd integrate(
    OdeRightHandSide& rhs, const RosenbrockWOptions& o, Eigen::VectorXd y, double t_end,
    OdeCounts* counts,
    const std::function<void(double t, const Eigen::VectorXd& y)>& on_step = {}) {
  RosenbrockW method(static_cast<int>(y.size()), o);
  Eigen::VectorXd f(y.size()), y_new(y.size());
  double t = 0;
  while (t < t_end) {
    rhs.derivative(t, y, f);
    t = method.step(rhs, t, y, f, t_end, y_new);
    y = y_new;
    if (on_step) on_step(t, y);
  }
  EXPECT_EQ(t, t_end);  // the last step ends exactly there
  if (counts) *counts = method.counts();
  return y;
}

double error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(RosenbrockW, SolvesAStiffLinearSystemWithStepsThatFollowTheSlowMode) {
  StiffLinear rhs;
  const Eigen::Vector3d y0(1.0, -2.0, 0.5);
  RosenbrockWOptions o;
  o.accuracy = 1e-6;
  OdeCounts counts;
  const Eigen::VectorXd y = integrate(rhs, o, y0, 2.0, &counts);
  EXPECT_LT(error(y, rhs.exact(2.0, y0)), 1e-5);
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

// A right-hand side that cannot be evaluated beyond a time makes the steps
// smaller until they stay before it; one that never can fails with a
// StepFailure, not a hang.
class Unevaluable : public OdeRightHandSide {
 public:
  bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    ydot = -y;
    return t < 0.5;
  }
  void jacobian(double, const Eigen::VectorXd&, const Eigen::VectorXd&,
                Eigen::MatrixXd& A) override {
    A.setIdentity();
    A *= -1;
  }
};

TEST(RosenbrockW, FailsWithAStepFailureWhereTheRightHandSideCannotBeEvaluated) {
  Unevaluable rhs;
  RosenbrockW method(1, RosenbrockWOptions{});
  Eigen::VectorXd y(1), f(1), y_new(1);
  y[0] = 1.0;
  f[0] = -1.0;
  double t = 0;
  EXPECT_THROW(
      {
        while (t < 1.0) {
          t = method.step(rhs, t, y, f, 1.0, y_new);
          y = y_new;
          f = -y;
        }
      },
      StepFailure);
  EXPECT_LT(t, 0.5);
  EXPECT_NEAR(y[0], std::exp(-t), 1e-4);
}

}  // namespace
}  // namespace ehtm
