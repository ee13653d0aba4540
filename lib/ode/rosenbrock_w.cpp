#include "ode/rosenbrock_w.h"

#include <algorithm>
#include <cmath>

namespace ehtm {

namespace {

// ROS34PW2 (Rang and Angermann 2005, table 3): alpha_ij, gamma_ij, b, bhat.
constexpr int kStages = 4;
constexpr double kGamma = 4.3586652150845900e-01;
constexpr double kAlpha[kStages][kStages] = {
    {0, 0, 0, 0},
    {8.7173304301691801e-01, 0, 0, 0},
    {8.4457060015369423e-01, -1.1299064236484185e-01, 0, 0},
    {0, 0, 1, 0}};
constexpr double kGammaOff[kStages][kStages] = {
    {0, 0, 0, 0},
    {-8.7173304301691801e-01, 0, 0, 0},
    {-9.0338057013044082e-01, 5.4180672388095326e-02, 0, 0},
    {2.4212380706095346e-01, -1.2232505839045147e+00, 5.4526025533510214e-01, 0}};
constexpr double kB[kStages] = {2.4212380706095346e-01, -1.2232505839045147e+00,
                                1.5452602553351020e+00, 4.3586652150845900e-01};
constexpr double kBHat[kStages] = {3.7810903145819369e-01, -9.6042292212423178e-02,
                                   5.0000000000000000e-01, 2.1793326075422950e-01};

constexpr int kErrorOrder = 2;  // the embedded solution's order (local error ~ h^3)

}  // namespace

RosenbrockW::RosenbrockW(int n, const RosenbrockWOptions& options)
    : options_(options),
      h_(firstStep(options)),
      A_(n, n),
      W_(n, n),
      stage_y_(n),
      stage_f_(n),
      rhs_vec_(n),
      error_(n) {
  for (Eigen::VectorXd& k : k_) k.resize(n);
}

bool RosenbrockW::attempt(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
                          const Eigen::VectorXd& f, double h, Eigen::VectorXd& y_new,
                          double* err) {
  for (int i = 0; i < kStages; ++i) {
    double alpha_i = 0;
    if (i == 0) {
      stage_f_ = f;
    } else {
      stage_y_ = y;
      rhs_vec_.setZero();  // sum_j gamma_ij k_j
      for (int j = 0; j < i; ++j) {
        alpha_i += kAlpha[i][j];
        if (kAlpha[i][j] != 0) stage_y_ += kAlpha[i][j] * k_[j];
        rhs_vec_ += kGammaOff[i][j] * k_[j];
      }
      ++counts_.evaluations;
      if (!rhs.derivative(t + alpha_i * h, stage_y_, stage_f_)) return false;
      if (!stage_f_.allFinite()) return false;
    }
    if (i == 0) {
      k_[i] = lu_.solve(h * stage_f_);
    } else {
      k_[i] = lu_.solve(h * (stage_f_ + A_ * rhs_vec_));
    }
  }
  y_new = y;
  error_.setZero();
  for (int i = 0; i < kStages; ++i) {
    y_new += kB[i] * k_[i];
    error_ += (kB[i] - kBHat[i]) * k_[i];
  }
  *err = errorNorm(options_.accuracy, y, y_new, error_);
  return std::isfinite(*err);
}

double RosenbrockW::step(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
                         const Eigen::VectorXd& f, double t_end, Eigen::VectorXd& y_new) {
  const bool fixed = options_.fixed_step_s > 0;
  for (;;) {
    const auto [h, last] = planStep(options_, h_, t, t_end, unevaluable_);
    if (jacobian_age_ < 0 || jacobian_age_ >= options_.jacobian_reuse_steps) {
      rhs.jacobian(t, y, f, A_);
      ++counts_.jacobians;
      jacobian_age_ = 0;
      factored_h_ = 0;
      if (!A_.allFinite()) throw StepFailure("the Jacobian is not finite");
    }
    if (h != factored_h_) {
      W_ = -h * kGamma * A_;
      W_.diagonal().array() += 1.0;
      lu_.compute(W_);
      factored_h_ = h;
    }
    double err = 0;
    const bool ok = attempt(rhs, t, y, f, h, y_new, &err);
    unevaluable_ = !ok;
    requireEvaluatedFixedStep(options_, ok);
    if (fixed || (ok && err <= 1)) {
      ++counts_.steps;
      ++jacobian_age_;
      if (!fixed)
        h_ = std::max(h * stepFactor(err, kErrorOrder, 4.0),
                      last ? std::min(h_, 4 * h) : 0.0);
      return last ? t_end : t + h;
    }
    ++counts_.rejections;
    h_ = h * (ok ? stepFactor(err, kErrorOrder, 0.9) : 0.25);
    // A rejection with an old matrix: evaluate it again first.
    if (jacobian_age_ > 0) jacobian_age_ = options_.jacobian_reuse_steps;
  }
}

}  // namespace ehtm
