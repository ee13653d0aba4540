#pragma once
// Serial damping element (paper Eqs. A9, A10):
//   F_SDE = d_SEmax ((1 - R_SE) (F_CE + F_PEE)/F_max + R_SE) (v_MTU - v_CE),
//   d_SEmax = D_SE F_max A_rel0 / (l_CEopt B_rel0).

#include "muscle/muscle_model.h"

namespace ehtm {

inline double serialDampingForce(const MuscleModel& muscle, double F_CE, double F_PEE,
                                 double v_MTU, double v_CE) {
  const MuscleParameters& p = muscle.params();
  return muscle.derived().d_SEmax * ((1.0 - p.R_SE) * (F_CE + F_PEE) / p.F_max + p.R_SE) *
         (v_MTU - v_CE);
}

}  // namespace ehtm
