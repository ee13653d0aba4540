#include "muscle/muscle_model.h"

#include <cmath>

namespace ehtm {

DerivedConstants deriveConstants(const MuscleParameters& p) {
  DerivedConstants d;
  d.l_PEE0 = p.L_PEE0 * p.l_CEopt;
  d.K_PEE =
      p.F_PEE * p.F_max / std::pow(p.l_CEopt * (p.dW_des + 1.0 - p.L_PEE0), p.nu_PEE);
  d.l_SEEnll = (1.0 + p.dU_SEEnll) * p.l_SEE0;
  d.nu_SEE = p.dU_SEEnll / p.dU_SEEl;
  d.K_SEEnl = p.dF_SEE0 / std::pow(p.dU_SEEnll * p.l_SEE0, d.nu_SEE);
  d.K_SEEl = p.dF_SEE0 / (p.dU_SEEl * p.l_SEE0);
  d.d_SEmax = p.D_SE * p.F_max * p.A_rel0 / (p.l_CEopt * p.B_rel0);
  return d;
}

MuscleModel::MuscleModel(const MuscleParameters& params, const std::string& context)
    : params_(params) {
  validate(params_, context);
  derived_ = deriveConstants(params_);
}

}  // namespace ehtm
