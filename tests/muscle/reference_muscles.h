#pragma once
// Muscles used across tests.

#include "muscle/muscle_parameters.h"

namespace ehtm::testing {

/// The default muscle of the MATLAB reference (Haeufle et al. 2014,
/// muscle_param_mus01.m), as quoted in shared/reference/ehtm-model.md.
inline MuscleParameters haeufleMus01() {
  MuscleParameters p = withTable1Defaults(1420.0, 0.092, 0.172);
  p.dW_des = 0.35;
  p.dW_asc = 0.35;
  p.nu_CEdes = 1.5;
  p.nu_CEasc = 3.0;
  p.A_rel0 = 0.25;
  p.B_rel0 = 2.25;
  p.S_ecc = 2.0;
  p.F_ecc = 1.5;
  p.L_PEE0 = 0.9;
  p.nu_PEE = 2.5;
  p.F_PEE = 2.0;
  p.D_SE = 0.3;
  p.R_SE = 0.01;
  p.dU_SEEnll = 0.0425;
  p.dU_SEEl = 0.017;
  p.dF_SEE0 = 568.0;
  return p;
}

/// Biceps long head of the paper's Table 5 (VIVA female arm), Table 1 defaults.
inline MuscleParameters vivaBicepsLongHead() {
  return withTable1Defaults(283.0, 0.10918, 0.19362);
}

}  // namespace ehtm::testing
