#pragma once
// Problems with known solutions for the one-step methods of lib/ode, and a
// loop that integrates one over an interval.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>

#include "ode/ode_method.h"

namespace ehtm::test {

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

// Steps y' = -y (Unevaluable) towards 1 s: the method must end with a
// StepFailure before 0.5 s (not hang), its last y within `tolerance` of
// exp(-t).
inline void expectStepFailureBeforeTheUnevaluableTime(OdeMethod& method,
                                                      double tolerance) {
  Unevaluable rhs;
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 1.0), f = -y, y_new(1);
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
  EXPECT_NEAR(y[0], std::exp(-t), tolerance);
}

// Integrates from t = 0 to t_end with `method`, handing each step's end to
// `on_step`; returns y(t_end).
inline Eigen::VectorXd integrate(
    OdeRightHandSide& rhs, OdeMethod& method, Eigen::VectorXd y, double t_end,
    const std::function<void(double t, const Eigen::VectorXd& y)>& on_step = {}) {
  Eigen::VectorXd f(y.size()), y_new(y.size());
  double t = 0;
  while (t < t_end) {
    rhs.derivative(t, y, f);
    t = method.step(rhs, t, y, f, t_end, y_new);
    y = y_new;
    if (on_step) on_step(t, y);
  }
  EXPECT_EQ(t, t_end);  // the last step ends exactly there
  return y;
}

inline double maxError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace ehtm::test
