#include "muscle/initial_equilibrium.h"

#include <algorithm>
#include <array>
#include <boost/math/tools/roots.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "common/input_error.h"
#include "muscle/activation_dynamics.h"
#include "muscle/hill3_muscle.h"
#include "muscle/isometric_force_length.h"
#include "muscle/parallel_elastic_element.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

double isometricBalanceResidual(const MuscleModel& muscle, double l_CE, double l_MTU,
                                double q) {
  const MuscleParameters& p = muscle.params();
  return serialElasticForce(muscle, l_MTU - l_CE) -
         p.F_max * q * isometricForceLength(p, l_CE) - parallelElasticForce(muscle, l_CE);
}

namespace {

// Every root in (0, l_MTU) lies in [l_MTU - l_SEE(F_max + F_PEE(hi)), hi],
// hi = l_MTU - l_SEE0: above hi the tendon is slack and the residual is
// -F_CE - F_PEE < 0; below the lower end the tendon pulls more than the
// fibre can (q F_isom <= 1, F_PEE rising), so the residual is > 0. A
// bracket some 20 times narrower than [0, l_MTU], with the same roots.
// False (nothing written) where its ends do not change sign: the caller
// takes [0, l_MTU].
template <class Residual>
bool tightBracket(const MuscleModel& muscle, double l_MTU, const Residual& residual,
                  double* lo, double* hi, double* r_lo, double* r_hi) {
  const MuscleParameters& p = muscle.params();
  const double top = l_MTU - p.l_SEE0;
  if (!(top > 0.0)) return false;
  const double force_bound = p.F_max + parallelElasticForce(muscle, top);
  const double bottom =
      std::max(0.0, l_MTU - serialElasticLengthAtForce(muscle, force_bound));
  const double r_top = residual(top);
  if (!(r_top < 0.0)) return false;
  const double r_bottom = residual(bottom);
  if (!(r_bottom > 0.0)) return false;
  *lo = bottom;
  *hi = top;
  *r_lo = r_bottom;
  *r_hi = r_top;
  return true;
}

// The bracket hint +- kHintHalfWidth l_CEopt, inside (0, l_MTU - l_SEE0),
// if its ends change sign. A hint from a nearby problem (the last point of
// a search) holds the root there mostly: 6.4 evaluations a root instead of
// 10 in the equilibrium search. False (nothing written) otherwise.
constexpr double kHintHalfWidth = 1e-4;
template <class Residual>
bool hintBracket(const MuscleModel& muscle, double l_MTU, double hint,
                 const Residual& residual, double* lo, double* hi, double* r_lo,
                 double* r_hi) {
  const MuscleParameters& p = muscle.params();
  const double a = hint - kHintHalfWidth * p.l_CEopt,
               b = hint + kHintHalfWidth * p.l_CEopt;
  if (!(a > 0.0) || !(b < l_MTU - p.l_SEE0)) return false;
  const double r_a = residual(a);
  if (!(r_a > 0.0)) return false;
  const double r_b = residual(b);
  if (!(r_b < 0.0)) return false;
  *lo = a;
  *hi = b;
  *r_lo = r_a;
  *r_hi = r_b;
  return true;
}

}  // namespace

FibreEquilibrium solveFibreEquilibrium(const MuscleModel& muscle, double l_MTU,
                                       double activation_state, double hint) {
  const MuscleParameters& p = muscle.params();
  const auto q_at = [&](double l_CE) {
    return activity(p.activation, activation_state, l_CE / p.l_CEopt);
  };
  // The solver's evaluations, kept so that the final bracket's ends are read
  // back rather than evaluated again (three of a root's 13 evaluations).
  struct Evaluation {
    double l_CE, q, r;
  };
  std::array<Evaluation, 16> seen{};
  std::size_t n_seen = 0;
  const auto residual = [&](double l_CE) {
    const double q = q_at(l_CE);
    const double r = isometricBalanceResidual(muscle, l_CE, l_MTU, q);
    seen[n_seen++ % seen.size()] = {l_CE, q, r};
    return r;
  };
  const auto evaluation_at = [&](double l_CE) {
    for (std::size_t k = 0; k < std::min(n_seen, seen.size()); ++k) {
      const Evaluation& e = seen[(n_seen - 1 - k) % seen.size()];
      if (e.l_CE == l_CE) return e;
    }
    residual(l_CE);
    return seen[(n_seen - 1) % seen.size()];
  };
  double lo = 0.0, hi = l_MTU, r_lo = 0.0, r_hi = 0.0;
  if (!(std::isfinite(hint) &&
        hintBracket(muscle, l_MTU, hint, residual, &lo, &hi, &r_lo, &r_hi)) &&
      !tightBracket(muscle, l_MTU, residual, &lo, &hi, &r_lo, &r_hi)) {
    lo = 0.0;
    hi = l_MTU;
    r_lo = residual(lo);
    r_hi = residual(hi);
  }
  if (!(l_MTU > 0.0) || !(r_lo > 0.0) || !(r_hi < 0.0)) {
    throw NoFibreEquilibrium(
        "no fibre force equilibrium for l_MTU = " + formatNumber(l_MTU) +
        " m: the residual F_SEE - F_CE - F_PEE does not change sign on [0, l_MTU] (" +
        formatNumber(r_lo) + " N to " + formatNumber(r_hi) +
        " N); the MTU is slack (l_SEE0 = " + formatNumber(p.l_SEE0) + " m)");
  }
  std::uintmax_t max_iter = 200;
  const boost::math::tools::eps_tolerance<double> tol(
      std::numeric_limits<double>::digits - 2);
  const auto bracket =
      boost::math::tools::toms748_solve(residual, lo, hi, r_lo, r_hi, tol, max_iter);
  // Of the final bracket, report the end with the smaller residual.
  const Evaluation a = evaluation_at(bracket.first);
  const Evaluation b = evaluation_at(bracket.second);
  const Evaluation& e = std::fabs(a.r) <= std::fabs(b.r) ? a : b;
  return {e.l_CE, e.q, e.r};
}

namespace {

// d(F_max q F_isom + F_PEE)/dl_CE at rest [N/m].
double fibreStiffness(const MuscleModel& muscle, double l_CE, double activation_state,
                      double q) {
  const MuscleParameters& p = muscle.params();
  const double dq_dl =
      activityLengthSlope(p.activation, activation_state, l_CE / p.l_CEopt) / p.l_CEopt;
  return p.F_max * (dq_dl * isometricForceLength(p, l_CE) +
                    q * isometricForceLengthSlope(p, l_CE)) +
         parallelElasticStiffness(muscle, l_CE);
}

}  // namespace

RestingMuscle restingMuscle(const MuscleModel& muscle, MuscleType type, double l_MTU,
                            double activation_state, double hint) {
  const MuscleParameters& p = muscle.params();
  if (type == MuscleType::kHill3) {
    const double l_CE = l_MTU - p.l_SEE0;
    const double q = activity(p.activation, activation_state, l_CE / p.l_CEopt);
    return {l_CE, hill3Forces(muscle, l_CE, 0.0, q).F_MTU,
            fibreStiffness(muscle, l_CE, activation_state, q)};
  }
  const FibreEquilibrium eq =
      solveFibreEquilibrium(muscle, l_MTU, activation_state, hint);
  const double k_F = fibreStiffness(muscle, eq.l_CE, activation_state, eq.q);
  const double k_SEE = serialElasticStiffness(muscle, l_MTU - eq.l_CE);
  return {eq.l_CE, serialElasticForce(muscle, l_MTU - eq.l_CE),
          k_SEE * k_F / (k_SEE + k_F)};
}

}  // namespace ehtm
