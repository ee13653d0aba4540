#pragma once
// Serial elastic element, the tendon (paper Eqs. A7, A8):
//   F_SEE = 0                                   l_SEE <= l_SEE0
//         = K_SEEnl (l_SEE - l_SEE0)^nu_SEE     l_SEE0 < l_SEE < l_SEEnll
//         = dF_SEE0 + K_SEEl (l_SEE - l_SEEnll) l_SEE >= l_SEEnll
// Value and slope are continuous at l_SEEnll by the choice of K_SEEnl, K_SEEl.

#include <cmath>

#include "muscle/muscle_model.h"
#include "muscle/table1_power.h"

namespace ehtm {

inline double serialElasticForce(const MuscleModel& muscle, double l_SEE) {
  const MuscleParameters& p = muscle.params();
  const DerivedConstants& d = muscle.derived();
  if (l_SEE <= p.l_SEE0) return 0.0;
  if (l_SEE < d.l_SEEnll) return d.K_SEEnl * tablePower(l_SEE - p.l_SEE0, d.nu_SEE);
  return p.dF_SEE0 + d.K_SEEl * (l_SEE - d.l_SEEnll);
}

/// dF_SEE/dl_SEE [N/m]: continuous, 0 while slack.
inline double serialElasticStiffness(const MuscleModel& muscle, double l_SEE) {
  const MuscleParameters& p = muscle.params();
  const DerivedConstants& d = muscle.derived();
  if (l_SEE <= p.l_SEE0) return 0.0;
  if (l_SEE < d.l_SEEnll)
    return d.nu_SEE * d.K_SEEnl * tablePower(l_SEE - p.l_SEE0, d.nu_SEE - 1);
  return d.K_SEEl;
}

/// The inverse: the SEE length that carries a force F >= 0 (l_SEE0 for F = 0).
inline double serialElasticLengthAtForce(const MuscleModel& muscle, double F) {
  const MuscleParameters& p = muscle.params();
  const DerivedConstants& d = muscle.derived();
  if (F >= p.dF_SEE0) return d.l_SEEnll + (F - p.dF_SEE0) / d.K_SEEl;
  return p.l_SEE0 + std::pow(F / d.K_SEEnl, 1.0 / d.nu_SEE);
}

}  // namespace ehtm
