#include "muscle/contraction_dynamics.h"

#include <cmath>

#include "muscle/contractile_element.h"
#include "muscle/isometric_force_length.h"
#include "muscle/muscle_limits.h"
#include "muscle/parallel_elastic_element.h"
#include "muscle/serial_damping_element.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {
namespace {

struct Quadratic {
  double C2, C1, C0;
};

// Eq. B13 for one set of Hill constants.
Quadratic balanceQuadratic(const MuscleModel& muscle, const HillConstants& hill,
                           const ContractionState& x, double F_isom, double F_PEE,
                           double F_SEE) {
  const MuscleParameters& p = muscle.params();
  const double d = muscle.derived().d_SEmax;
  const double lB = p.l_CEopt * hill.B_rel;
  const double D0 = lB * d * (p.R_SE + (1.0 - p.R_SE) * (x.q * F_isom + F_PEE / p.F_max));
  const double C2 = d * (p.R_SE - (hill.A_rel - F_PEE / p.F_max) * (1.0 - p.R_SE));
  const double C1 = -C2 * x.v_MTU - D0 - F_SEE + F_PEE - p.F_max * hill.A_rel;
  const double C0 = D0 * x.v_MTU + lB * (F_SEE - F_PEE - p.F_max * x.q * F_isom);
  return {C2, C1, C0};
}

// The root (-C1 - sign * sqrt(disc)) / (2 C2), computed without cancellation.
// sign = +1: the concentric root of Eq. B12, sign = -1: the eccentric root.
bool solveRoot(const Quadratic& k, double sign, double* v) {
  const double disc = k.C1 * k.C1 - 4.0 * k.C2 * k.C0;
  if (disc < 0.0) {
    *v = 0.0;
    return false;
  }
  const double s = std::sqrt(disc);
  // (-C1 - sign s) and (-C1 + sign s) multiply to 4 C2 C0; use whichever of the
  // two has no cancellation.
  const double wanted = -k.C1 - sign * s;
  const double other = -k.C1 + sign * s;
  if (std::fabs(wanted) >= std::fabs(other) && k.C2 != 0.0) {
    *v = wanted / (2.0 * k.C2);
  } else {
    *v = other != 0.0 ? 2.0 * k.C0 / other : 0.0;
  }
  return true;
}

}  // namespace

ContractionResult contractionDynamics(const MuscleModel& muscle,
                                      const ContractionState& x) {
  const MuscleParameters& p = muscle.params();
  ContractionResult r;
  r.F_isom = isometricForceLength(p, x.l_CE);
  r.F_PEE = parallelElasticForce(muscle, x.l_CE);
  r.F_SEE = serialElasticForce(muscle, x.l_MTU - x.l_CE);

  HillConstants hill = concentricHillConstants(p, x.l_CE, r.F_isom, x.q);
  double v = 0.0;
  bool real =
      solveRoot(balanceQuadratic(muscle, hill, x, r.F_isom, r.F_PEE, r.F_SEE), +1.0, &v);
  if (v > 0.0) {
    r.branch = ContractionBranch::kEccentric;
    hill = eccentricHillConstants(p, hill, r.F_isom, x.q);
    real = solveRoot(balanceQuadratic(muscle, hill, x, r.F_isom, r.F_PEE, r.F_SEE), -1.0,
                     &v);
  }
  r.discriminant_negative = !real;

  const double l_rel = x.l_CE / p.l_CEopt;
  if ((l_rel <= kFibreLengthMinRel && v < 0.0) ||
      (l_rel >= kFibreLengthMaxRel && v > 0.0)) {
    v = 0.0;
    r.length_guard = true;
  }

  r.v_CE = v;
  r.F_CE = contractileForce(p, hill, r.F_isom, x.q, v);
  r.F_SDE = serialDampingForce(muscle, r.F_CE, r.F_PEE, x.v_MTU, v);
  r.F_MTU = r.F_SEE + r.F_SDE;
  return r;
}

}  // namespace ehtm
