#pragma once
// Contraction dynamics of the EHTM (paper Eqs. A2, B11-B13): the fibre speed
// v_CE that satisfies the force balance at the point between the CE/PEE and
// the SEE/SDE,
//   F_CE(v_CE) + F_PEE = F_SEE + F_SDE(v_CE),                          (A2)
// which with the Hill hyperbola is a quadratic C2 v^2 + C1 v + C0 = 0 (B11),
// solved in closed form: first with the concentric Hill constants and the
// concentric root; if that root is positive, again with the eccentric
// constants and the eccentric root (B12).
//
// Numerical choices (documented deviations from the reference's text):
// - each root is taken in the cancellation-free of its two equal forms,
//   (-C1 -/+ s)/(2 C2) or 2 C0/(-C1 +/- s), so that it stays exact when C2 -> 0
//   (the linear limit v = -C0/C1);
// - a negative discriminant gives v_CE = 0, as in both reference codes, and is
//   flagged (`discriminant_negative`);
// - umat41's guards: v_CE = 0 when the fibre would shorten below 0.01 l_CEopt
//   or lengthen beyond 1.99 l_CEopt; flagged (`length_guard`). Whenever a flag
//   is set, A2 need not hold.

#include "muscle/muscle_model.h"

namespace ehtm {

enum class ContractionBranch { kConcentric, kEccentric };

struct ContractionState {
  double l_CE;   ///< fibre length [m]
  double l_MTU;  ///< muscle-tendon unit length [m]
  double v_MTU;  ///< MTU lengthening speed [m/s]
  double q;      ///< activity [-], in (0, 1]
};

struct ContractionResult {
  double v_CE{};    ///< fibre lengthening speed [m/s]
  double F_isom{};  ///< force-length factor [-]
  double F_CE{};    ///< [N]
  double F_PEE{};   ///< [N]
  double F_SEE{};   ///< [N]
  double F_SDE{};   ///< [N]
  double F_MTU{};   ///< force the MTU pulls with, F_SEE + F_SDE [N]
  ContractionBranch branch{ContractionBranch::kConcentric};
  bool discriminant_negative{false};
  bool length_guard{false};
};

ContractionResult contractionDynamics(const MuscleModel& muscle,
                                      const ContractionState& x);

}  // namespace ehtm
