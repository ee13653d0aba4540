#include "muscle/hill3_muscle.h"

#include <algorithm>

#include "muscle/contractile_element.h"
#include "muscle/isometric_force_length.h"
#include "muscle/parallel_elastic_element.h"

namespace ehtm {

Hill3Result hill3Forces(const MuscleModel& muscle, double l_CE, double v_CE, double q) {
  const MuscleParameters& p = muscle.params();
  Hill3Result r{};
  r.F_isom = isometricForceLength(p, l_CE);
  const HillConstants con{p.A_rel0, p.B_rel0};
  if (v_CE <= 0.0) {
    r.F_CE = std::max(0.0, contractileForce(p, con, r.F_isom, q, v_CE));
  } else {
    r.F_CE = contractileForce(p, eccentricHillConstants(p, con, r.F_isom, q), r.F_isom, q,
                              v_CE);
  }
  r.F_PEE = parallelElasticForce(muscle, l_CE);
  r.F_damp = kHill3ParallelDamping * p.F_max * p.A_rel0 / (p.l_CEopt * p.B_rel0) * v_CE;
  r.F_MTU = r.F_CE + r.F_PEE + r.F_damp;
  return r;
}

}  // namespace ehtm
