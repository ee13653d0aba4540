#include "ode/dormand_prince.h"

#include <algorithm>
#include <cmath>

namespace ehtm {

namespace {

// The Dormand-Prince 5(4) tableau: c_i, a_ij, b_i (order 5, also the last
// row of a), and b_i - bhat_i (bhat of order 4).
constexpr int kStages = 7;
constexpr int kErrorOrder = 4;
constexpr double kC[kStages] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
constexpr double kA[kStages][kStages] = {
    {0, 0, 0, 0, 0, 0, 0},
    {1.0 / 5, 0, 0, 0, 0, 0, 0},
    {3.0 / 40, 9.0 / 40, 0, 0, 0, 0, 0},
    {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0, 0},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0, 0},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0, 0},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0}};
constexpr double kE[kStages] = {71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
                                -17253.0 / 339200, 22.0 / 525, -1.0 / 40};

// Shampine's continuous extension (Hairer, Norsett and Wanner I, section
// II.6, and dopri5's CONTD5): the weights of h k_i in its last term.
constexpr double kD[kStages] = {
    -12715105075.0 / 11282082432.0,  0,
    87487479700.0 / 32700410799.0,   -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0};

// Lund's PI stabilisation (Hairer, Norsett and Wanner I, section II.4, and
// their code dopri5): beta = 0.04.
constexpr double kBeta = 0.04;

}  // namespace

double DormandPrince::piFactor(double err, double largest) const {
  if (!(err > 0)) return largest;
  const double factor = 0.9 * std::pow(err, -(1.0 / (kErrorOrder + 1) - 0.75 * kBeta)) *
                        std::pow(previous_err_, kBeta);
  return std::clamp(factor, 0.2, largest);
}

DormandPrince::DormandPrince(int n, const OdeOptions& options)
    : options_(options), h_(firstStep(options)), stage_y_(n), error_(n), dense_(n) {
  for (Eigen::VectorXd& k : k_) k.resize(n);
}

bool DormandPrince::attempt(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
                            const Eigen::VectorXd& f, double h, Eigen::VectorXd& y_new,
                            double* err) {
  k_[0] = f;
  for (int i = 1; i < kStages; ++i) {
    Eigen::VectorXd& stage = i + 1 == kStages ? y_new : stage_y_;
    stage = y;
    for (int j = 0; j < i; ++j) {
      if (kA[i][j] != 0) stage += (h * kA[i][j]) * k_[j];
    }
    ++counts_.evaluations;
    if (!rhs.derivative(i + 1 == kStages ? t + h : t + kC[i] * h, stage, k_[i]) ||
        !k_[i].allFinite())
      return false;
  }
  error_.setZero();
  for (int i = 0; i < kStages; ++i) {
    if (kE[i] != 0) error_ += (h * kE[i]) * k_[i];
  }
  *err = errorNorm(options_.accuracy, y, y_new, error_);
  return std::isfinite(*err);
}

double DormandPrince::step(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
                           const Eigen::VectorXd& f, double t_end,
                           Eigen::VectorXd& y_new) {
  const bool fixed = options_.fixed_step_s > 0;
  bool rejected = false;
  for (;;) {
    const auto [h, last] = planStep(options_, h_, t, t_end, unevaluable_);
    double err = 0;
    const bool ok = attempt(rhs, t, y, f, h, y_new, &err);
    unevaluable_ = !ok;
    requireEvaluatedFixedStep(options_, ok);
    if (fixed || (ok && err <= 1)) {
      ++counts_.steps;
      dense_.setZero();
      for (int i = 0; i < kStages; ++i) {
        if (kD[i] != 0) dense_ += (h * kD[i]) * k_[i];
      }
      if (!fixed) {
        // A last step shortened to reach t_end keeps the proposal it had.
        const double next = h * piFactor(err, rejected ? 1.0 : 5.0);
        h_ = last ? std::max(next, std::min(h_, 5 * h)) : next;
        previous_err_ = std::max(err, 1e-4);
      }
      return last ? t_end : t + h;
    }
    ++counts_.rejections;
    rejected = true;
    h_ = h * (ok ? stepFactor(err, kErrorOrder, 0.9) : 0.25);
  }
}

}  // namespace ehtm
