#include "muscle/activation_dynamics.h"

#include <algorithm>

#include "muscle/muscle_limits.h"

namespace ehtm {

int activationStateCount(ActivationModel model) {
  return model == ActivationModel::kConstant ? 0 : 1;
}

double restingActivationState(const ActivationParameters& a) {
  switch (a.model) {
    case ActivationModel::kZajac:
      return a.q0;
    case ActivationModel::kHatze:
    case ActivationModel::kHatzeSimplified:
      return 0.0;
    case ActivationModel::kConstant:
      return a.q;
  }
  return 0.0;
}

double steadyActivationState(const ActivationParameters& a, double stim) {
  switch (a.model) {
    case ActivationModel::kZajac:
      return a.q0 + stim / (stim * (1.0 - a.beta_q) + a.beta_q);
    case ActivationModel::kHatze:
    case ActivationModel::kHatzeSimplified:
      return stim;
    case ActivationModel::kConstant:
      return a.q;
  }
  return 0.0;
}

double hatzeSensitivity(const ActivationParameters& a, double l_CE_rel) {
  const double l = std::min(l_CE_rel, kFibreLengthMaxRel);
  if (a.model == ActivationModel::kHatze)
    return a.c * a.eta * (a.k - 1.0) / (a.k - l) * l;
  return a.c * a.eta * l;
}

double activity(const ActivationParameters& a, double state, double l_CE_rel) {
  switch (a.model) {
    case ActivationModel::kZajac:
      return std::clamp(state, a.q0, 1.0);
    case ActivationModel::kHatze:
    case ActivationModel::kHatzeSimplified: {
      const double x = hatzeSensitivity(a, l_CE_rel) * std::max(state, 0.0);
      const double x3 = x * x * x;
      return (a.q0 + x3) / (1.0 + x3);
    }
    case ActivationModel::kConstant:
      return a.q;
  }
  return a.q0;
}

double activityLengthSlope(const ActivationParameters& a, double state, double l_CE_rel) {
  if (a.model != ActivationModel::kHatze && a.model != ActivationModel::kHatzeSimplified)
    return 0.0;
  if (l_CE_rel > kFibreLengthMaxRel) return 0.0;
  const double gamma = std::max(state, 0.0);
  const double x = hatzeSensitivity(a, l_CE_rel) * gamma;
  const double x3 = x * x * x;
  // q = (q0 + x^3) / (1 + x^3): dq/dx = 3 x^2 (1 - q0) / (1 + x^3)^2.
  const double dq_dx = 3.0 * x * x * (1.0 - a.q0) / ((1.0 + x3) * (1.0 + x3));
  const double drho_dl =
      a.model == ActivationModel::kHatze
          ? a.c * a.eta * (a.k - 1.0) * a.k / ((a.k - l_CE_rel) * (a.k - l_CE_rel))
          : a.c * a.eta;
  return dq_dx * drho_dl * gamma;
}

double activationStateDerivative(const ActivationParameters& a, double state,
                                 double stim) {
  switch (a.model) {
    case ActivationModel::kZajac: {
      const double dq = state - a.q0;
      return (stim - stim * (1.0 - a.beta_q) * dq - a.beta_q * dq) / a.tau_q;
    }
    case ActivationModel::kHatze:
    case ActivationModel::kHatzeSimplified:
      return a.m * (stim - state);
    case ActivationModel::kConstant:
      return 0.0;
  }
  return 0.0;
}

}  // namespace ehtm
