#include "muscle/muscle_parameters.h"

#include <cmath>

#include "common/input_error.h"
#include "muscle/field_spec.h"
#include "muscle/muscle_limits.h"

namespace ehtm {

const char* activationModelName(ActivationModel model) {
  switch (model) {
    case ActivationModel::kZajac:
      return "zajac";
    case ActivationModel::kHatze:
      return "hatze";
    case ActivationModel::kHatzeSimplified:
      return "hatze_simplified";
    case ActivationModel::kConstant:
      return "constant";
  }
  return "unknown";
}

template <class Struct>
std::string FieldSpec<Struct>::rangeText() const {
  const auto bound = [](double v) {
    return std::isinf(v) ? std::string(v > 0 ? "inf" : "-inf") : formatNumber(v);
  };
  return std::string(lower_open ? "(" : "[") + bound(lower) + ", " + bound(upper) +
         (upper_open ? ")" : "]");
}
template struct FieldSpec<MuscleParameters>;
template struct FieldSpec<ActivationParameters>;

const std::vector<FieldSpec<MuscleParameters>>& muscleFieldSpecs() {
  using P = MuscleParameters;
  static const std::vector<FieldSpec<P>> specs = {
      {"F_max", &P::F_max, 0, true, kInf, true},
      {"l_CEopt", &P::l_CEopt, 0, true, kInf, true},
      {"l_SEE0", &P::l_SEE0, 0, true, kInf, true},
      {"dW_des", &P::dW_des, 0, true, kInf, true},
      {"dW_asc", &P::dW_asc, 0, true, kInf, true},
      {"nu_CEdes", &P::nu_CEdes, 0, true, kInf, true},
      {"nu_CEasc", &P::nu_CEasc, 0, true, kInf, true},
      {"A_rel0", &P::A_rel0, 0, true, kInf, true},
      {"B_rel0", &P::B_rel0, 0, true, kInf, true},
      {"S_ecc", &P::S_ecc, 0, true, kInf, true},
      // F_ecc = 1 makes the eccentric B_rel vanish (division by zero in F_CE).
      {"F_ecc", &P::F_ecc, 1, true, kInf, true},
      {"L_PEE0", &P::L_PEE0, 0, true, kInf, true},
      {"nu_PEE", &P::nu_PEE, 0, true, kInf, true},
      {"F_PEE", &P::F_PEE, 0, false, kInf, true},
      {"dU_SEEnll", &P::dU_SEEnll, 0, true, kInf, true},
      {"dU_SEEl", &P::dU_SEEl, 0, true, kInf, true},
      {"dF_SEE0", &P::dF_SEE0, 0, true, kInf, true},
      // Without serial damping an eccentric overload has no finite v_CE.
      {"D_SE", &P::D_SE, 0, true, kInf, true},
      {"R_SE", &P::R_SE, 0, false, 1, false},
  };
  return specs;
}

std::vector<FieldSpec<ActivationParameters>> activationFieldSpecs(ActivationModel model) {
  using A = ActivationParameters;
  switch (model) {
    case ActivationModel::kZajac:
      return {{"q0", &A::q0, 0, true, 1, true},
              {"tau_q", &A::tau_q, 0, true, kInf, true},
              {"beta_q", &A::beta_q, 0, true, kInf, true}};
    case ActivationModel::kHatze:
      // q must stay positive: the eccentric Hill constants divide by q F_isom.
      // rho(l_CE) has a pole at l_CE/l_CEopt = k; k must lie beyond the
      // longest fibre the contraction dynamics admit.
      return {{"q0", &A::q0, 0, true, 1, true},
              {"m", &A::m, 0, true, kInf, true},
              {"c", &A::c, 0, true, kInf, true},
              {"eta", &A::eta, 0, true, kInf, true},
              {"k", &A::k, kFibreLengthMaxRel, true, kInf, true}};
    case ActivationModel::kHatzeSimplified:
      return {{"q0", &A::q0, 0, true, 1, true},
              {"m", &A::m, 0, true, kInf, true},
              {"c", &A::c, 0, true, kInf, true},
              {"eta", &A::eta, 0, true, kInf, true}};
    case ActivationModel::kConstant:
      return {{"q", &A::q, 0, true, 1, false}};
  }
  return {};
}

MuscleParameters withTable1Defaults(double F_max, double l_CEopt, double l_SEE0) {
  MuscleParameters p;
  p.F_max = F_max;
  p.l_CEopt = l_CEopt;
  p.l_SEE0 = l_SEE0;
  p.dF_SEE0 = 0.4 * F_max;
  return p;
}

void validate(const MuscleParameters& params, const std::string& context) {
  for (const auto& spec : muscleFieldSpecs()) {
    const double value = params.*(spec.member);
    if (!spec.contains(value))
      throw outOfRange(context, spec.name, value, spec.rangeText());
  }
  // K_PEE (Eq. A6) needs a positive bracket.
  if (!(params.L_PEE0 < params.dW_des + 1.0)) {
    throw InputError(context + ": field 'L_PEE0' = " + formatNumber(params.L_PEE0) +
                     " must be below 1 + dW_des = " + formatNumber(1.0 + params.dW_des) +
                     " (K_PEE, Eq. A6, is undefined otherwise)");
  }
  const std::string activation_context =
      context + ": activation (" + activationModelName(params.activation.model) + ")";
  for (const auto& spec : activationFieldSpecs(params.activation.model)) {
    const double value = params.activation.*(spec.member);
    if (!spec.contains(value)) {
      throw outOfRange(activation_context, spec.name, value, spec.rangeText());
    }
  }
}

}  // namespace ehtm
