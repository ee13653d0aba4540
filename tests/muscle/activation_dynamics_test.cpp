#include "muscle/activation_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "muscle/reference_muscles.h"

namespace ehtm {
namespace {

// Classic RK4 with a fine fixed step: accurate to far better than the tolerances below.
double integrate(const ActivationParameters& a, double state, double stim,
                 double duration) {
  const int n = 20000;
  const double h = duration / n;
  for (int i = 0; i < n; ++i) {
    const double k1 = activationStateDerivative(a, state, stim);
    const double k2 = activationStateDerivative(a, state + 0.5 * h * k1, stim);
    const double k3 = activationStateDerivative(a, state + 0.5 * h * k2, stim);
    const double k4 = activationStateDerivative(a, state + h * k3, stim);
    state += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return state;
}

ActivationParameters zajac() {
  ActivationParameters a;
  a.model = ActivationModel::kZajac;
  return a;
}

TEST(ZajacActivation, SteadyStateIsTheClosedForm) {
  const ActivationParameters a = zajac();
  for (double stim : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    const double q_star = a.q0 + stim / (stim * (1.0 - a.beta_q) + a.beta_q);
    EXPECT_DOUBLE_EQ(steadyActivationState(a, stim), q_star);
    EXPECT_NEAR(activationStateDerivative(a, q_star, stim), 0.0, 1e-12);
    EXPECT_NEAR(integrate(a, a.q0, stim, 2.0), q_star, 1e-9) << "stim " << stim;
    // The CE sees the state clipped to [q0, 1].
    EXPECT_DOUBLE_EQ(activity(a, q_star, 1.0), std::min(q_star, 1.0));
  }
}

TEST(ZajacActivation, StepResponseHasTimeConstantTauQRisingAndTauQOverBetaFalling) {
  const ActivationParameters a = zajac();
  // STIM = 1 from rest: q - q0 = 1 - exp(-t / tau_q).
  EXPECT_NEAR(integrate(a, a.q0, 1.0, a.tau_q) - a.q0, 1.0 - std::exp(-1.0), 1e-10);
  // STIM = 0 from q0 + 1: q - q0 = exp(-beta_q t / tau_q).
  EXPECT_NEAR(integrate(a, a.q0 + 1.0, 0.0, a.tau_q / a.beta_q) - a.q0, std::exp(-1.0),
              1e-10);
}

TEST(HatzeActivation, GammaSettlesToStimAndActivityFollowsEquationC15) {
  for (ActivationModel model :
       {ActivationModel::kHatze, ActivationModel::kHatzeSimplified}) {
    ActivationParameters a;
    a.model = model;
    for (double stim : {0.05, 0.2, 1.0}) {
      EXPECT_DOUBLE_EQ(steadyActivationState(a, stim), stim);
      EXPECT_NEAR(integrate(a, 0.0, stim, 3.0), stim, 1e-12);
      // At l_CE = l_CEopt both sensitivities are c eta.
      const double x = a.c * a.eta * stim;
      EXPECT_NEAR(activity(a, stim, 1.0), (a.q0 + x * x * x) / (1.0 + x * x * x), 1e-15);
    }
    EXPECT_DOUBLE_EQ(activity(a, 0.0, 1.0), a.q0);
    // First-order rate m: gamma(1/m) = 1 - exp(-1) for a unit step.
    EXPECT_NEAR(integrate(a, 0.0, 1.0, 1.0 / a.m), 1.0 - std::exp(-1.0), 1e-10);
  }
}

TEST(HatzeActivation, OriginalSensitivityGrowsFasterWithLength) {
  ActivationParameters original;
  original.model = ActivationModel::kHatze;
  ActivationParameters simplified;
  simplified.model = ActivationModel::kHatzeSimplified;
  EXPECT_DOUBLE_EQ(hatzeSensitivity(original, 1.0), hatzeSensitivity(simplified, 1.0));
  EXPECT_NEAR(hatzeSensitivity(original, 1.2),
              original.c * original.eta * (original.k - 1) / (original.k - 1.2) * 1.2,
              1e-12);
  EXPECT_GT(hatzeSensitivity(original, 1.2), hatzeSensitivity(simplified, 1.2));
  EXPECT_LT(hatzeSensitivity(original, 0.8), hatzeSensitivity(simplified, 0.8));
}

TEST(HatzeActivation, ActivitysLengthSlopeIsItsCentralDifference) {
  for (ActivationModel model :
       {ActivationModel::kHatze, ActivationModel::kHatzeSimplified}) {
    ActivationParameters a = testing::vivaBicepsLongHead().activation;
    a.model = model;
    const double h = 1e-7;
    for (double state : {0.0, 0.05, 0.3, 1.0}) {
      for (double l : {0.6, 1.0, 1.4, 1.9}) {
        const double fd =
            (activity(a, state, l + h) - activity(a, state, l - h)) / (2 * h);
        EXPECT_NEAR(activityLengthSlope(a, state, l), fd, 1e-7 * (1 + std::fabs(fd)))
            << activationModelName(model) << " state " << state << " l " << l;
      }
    }
    // Beyond the length guard rho, and so q, no longer change with length.
    EXPECT_EQ(activityLengthSlope(a, 0.5, 1.995), 0.0);
  }
  for (ActivationModel model : {ActivationModel::kZajac, ActivationModel::kConstant}) {
    ActivationParameters a = testing::vivaBicepsLongHead().activation;
    a.model = model;
    EXPECT_EQ(activityLengthSlope(a, 0.5, 1.2), 0.0);
  }
}

TEST(ConstantActivation, HasNoStateAndReturnsQ) {
  ActivationParameters a;
  a.model = ActivationModel::kConstant;
  a.q = 0.37;
  EXPECT_EQ(activationStateCount(a.model), 0);
  EXPECT_EQ(activationStateCount(ActivationModel::kZajac), 1);
  EXPECT_DOUBLE_EQ(activity(a, 123.0, 1.3), 0.37);
  EXPECT_EQ(activationStateDerivative(a, 0.0, 1.0), 0.0);
}

}  // namespace
}  // namespace ehtm
