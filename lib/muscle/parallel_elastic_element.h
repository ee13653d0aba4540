#pragma once
// Parallel elastic element (paper Eqs. A5, A6):
//   F_PEE(l_CE) = K_PEE (l_CE - l_PEE0)^nu_PEE  for l_CE >= l_PEE0, else 0.
// (The paper's A5 prints l_CEopt - l_PEE0 in the bracket; it is l_CE - l_PEE0.)
// Its stiffness dF_PEE/dl_CE = nu_PEE K_PEE (l_CE - l_PEE0)^(nu_PEE - 1).

#include <cmath>

#include "muscle/muscle_model.h"
#include "muscle/table1_power.h"

namespace ehtm {

inline double parallelElasticForce(const MuscleModel& muscle, double l_CE) {
  const DerivedConstants& d = muscle.derived();
  if (l_CE < d.l_PEE0) return 0.0;
  return d.K_PEE * tablePower(l_CE - d.l_PEE0, muscle.params().nu_PEE);
}

/// dF_PEE/dl_CE [N/m].
inline double parallelElasticStiffness(const MuscleModel& muscle, double l_CE) {
  const DerivedConstants& d = muscle.derived();
  if (l_CE < d.l_PEE0) return 0.0;
  const double nu = muscle.params().nu_PEE;
  return nu * d.K_PEE * tablePower(l_CE - d.l_PEE0, nu - 1.0);
}

}  // namespace ehtm
