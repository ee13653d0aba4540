#pragma once
// The controller inside each muscle (paper section 2.3): what stimulation
// STIM the muscle gives itself, from a schedule, from its own (delayed) fibre
// length and speed, and from a higher control layer. No Simbody here.
// clamp01(x) is x clipped to [0, 1]; l_del, v_del are l_CE, v_CE at t - delay.
//
//   alpha (Eq. 3):               STIM = clamp01(STIM_open(t))
//   lambda (Eq. 4):              STIM = clamp01(L),
//       L = (kp (l_del - lambda(t)) + kd (v_del - dlambda/dt)) / l_CEopt
//   hybrid, Kistemaker (Eq. 5):  STIM = clamp01(STIM_open + L)   (L may inhibit)
//   hybrid, standard (Eq. 6):    STIM = clamp01(clamp01(STIM_open) + clamp01(L))
//   stretch reflex (Eqs. 7-9):   l_CEref = l_CE(t_contr); for t >= t_contr + tau,
//       eps = (l_CE(t - tau) - l_CEref) / l_CEref, STIM = 1 if eps > omega else 0
//   Golgi tendon organ:          G_F = golgi_gain (F_del / F_max - golgi_reference),
//       F_del = F_SEE(t - golgi_delay_s), the muscle's own tendon force;
//   external (section 4.3):      G_F and the external input are added to any of
//       the above, the sum clipped to [0, 1]: STIM = clamp01(internal + G_F + ext).
//
// The Golgi term is the force feedback the paper names as its next step
// (section 5). A positive gain is excitatory, the positive force feedback of
// Geyer and Herr (2010, IEEE TNSRE 18:263) for the stance leg (their
// S = S0 + G F(t - dt) / F_max, with golgi_reference 0 and a 20 ms delay in
// the ankle); a negative gain is inhibitory, the autogenic (Ib) inhibition of
// the classical Golgi reflex, which unloads a muscle as its tendon force rises
// above golgi_reference F_max. G_F is linear and signed; only the total STIM
// is clipped, like the external input. It reads its own delay line sample (the
// tendon force is recorded with l_CE and v_CE on accepted steps) and, with
// history_start zero, is 0 until t = start + golgi_delay_s.
//
// Feedback gating: with `feedback_only_when_stretched` (umat41's behaviour)
// L acts only while l_del > lambda and is 0 otherwise; by default (false) L
// acts always, as Eqs. 4-6 are written. With `reflex_hold_while_stretched`
// (umat41) the reflex stays at 1 after firing while eps >= 0.

#include <algorithm>
#include <string>

#include "common/enum_names.h"
#include "common/field_table.h"
#include "common/piecewise_linear.h"
#include "control/delay_line.h"

namespace ehtm {

enum class ControllerType {
  kAlpha,
  kLambda,
  kHybridKistemaker,
  kHybridStandard,
  kReflex
};

/// "alpha", "lambda", "hybrid_kistemaker", "hybrid_standard", "reflex".
const EnumNames<ControllerType>& controllerTypeNames();
const char* controllerTypeName(ControllerType type);

/// What the delay line holds before the run's first sample: `initial` (the
/// default) the initial fibre length and speed, as if the muscle had rested
/// there, so that a delayed lambda controller acts from t = 0; `zero`
/// nothing, as umat41's ring buffer starts filled with zeros: the delayed
/// feedback term L is 0 until t = start + delay (the open-loop and external
/// parts act from the start). `initial` is the default because the runs
/// start at rest in an equilibrium: the delayed signal equals the present
/// one, and switching the feedback on at t = delay would be a step the
/// muscle never had.
enum class HistoryStart { kInitial, kZero };
const EnumNames<HistoryStart>& historyStartNames();  ///< "initial", "zero"

/// The lambda controller's gains unless a protocol says otherwise: those of
/// umat41 v2.0's public arm example (the one place they are set).
constexpr double kDefaultKp = 3.0;    ///< [-]
constexpr double kDefaultKd_s = 1.0;  ///< [s]

struct ControllerParameters {
  ControllerType type{ControllerType::kAlpha};
  PiecewiseLinear stim_open =
      PiecewiseLinear::constant(0.0);  ///< STIM_open(t) [-], in [0, 1]
  PiecewiseLinear lambda_m = PiecewiseLinear::constant(
      0.0);                   ///< target fibre length [m]; its slope is dlambda/dt
  double kp{kDefaultKp};      ///< position gain [-]
  double kd_s{kDefaultKd_s};  ///< speed gain [s]
  double delay_s{0.0};        ///< neural delay of the length feedback [s]
  bool feedback_only_when_stretched{false};
  HistoryStart history_start{HistoryStart::kInitial};
  double omega{0.02};     ///< reflex strain threshold [-]
  double t_contr_s{0.0};  ///< reflex controller start, where l_CEref is taken [s]
  double tau_s{0.0};      ///< reflex delay [s]
  bool reflex_hold_while_stretched{false};
  PiecewiseLinear external =
      PiecewiseLinear::constant(0.0);  ///< parallel input [-], in [0, 1]
  double golgi_gain{0.0};     ///< G of the Golgi term [-]: > 0 excitatory, < 0 inhibitory
  double golgi_delay_s{0.0};  ///< delay of the tendon force feedback [s]
  double golgi_reference{0.0};  ///< F_ref [-], the tendon force / F_max where G_F = 0
};

/// Whether the Golgi tendon organ term acts (a gain other than 0).
bool usesGolgi(const ControllerParameters& c);

/// The shortest neural delay [s] a controller may have (0 is no delay). The
/// integrator's step is limited to the delay (kMaxStepPerDelay), so a delay
/// of a nanosecond would take 3e9 steps for 3 s: an input error instead.
/// Physiological delays are 10-50 ms.
constexpr double kMinDelay_s = 1e-3;

/// InputError naming `context` and `field` unless `delay_s` is 0 or at least
/// kMinDelay_s: the one check of every delay (controllers, protocols, studies).
void checkDelay(const std::string& context, const std::string& field, double delay_s);

/// The controller block of a protocol (`controllers` entries), one table.
const FieldTable<ControllerParameters>& controllerTable();

/// InputError naming `context` and the field (the table's ranges: gains not
/// finite, schedules outside [0, 1]; delays neither 0 nor at least
/// kMinDelay_s; lambda <= 0 where used).
void validate(const ControllerParameters& c, const std::string& context);

/// A simulation with delayed feedback limits the integrator's step to this
/// fraction of the shortest delay, so that every delayed query of a trial
/// stage (at most one step ahead of the last accepted sample) falls inside
/// the recorded, accepted history and is never extrapolated.
constexpr double kMaxStepPerDelay = 1.0;

/// The longest delay this controller reads its history at [s].
double historyDelay(const ControllerParameters& c);
/// Whether the controller needs the delay line at all (lambda, hybrids, reflex).
bool needsHistory(const ControllerParameters& c);
/// Schedule breakpoints, including the reflex start.
std::vector<double> controllerBreakpoints(const ControllerParameters& c);

/// What the muscle remembers for its controller (a discrete state variable).
struct MuscleHistory {
  DelayLine line;
  double t_start{0.0};  ///< the first sample's time (the run's start)
  bool reference_set{false};
  double l_CEref{0.0};    ///< reflex reference length [m]
  bool reflex_on{false};  ///< reflex output at the last accepted step (hold option)
};

/// Adds the accepted-step sample at `now` and updates the reflex reference and
/// latch; drops samples older than any future query can need.
void recordSample(const ControllerParameters& c, const FibreSample& now,
                  MuscleHistory* history);

/// Each source's contribution, and the STIM fed to the activation dynamics.
struct StimulationParts {
  double open_loop{0};  ///< clamp01(STIM_open) where the type uses it
  double feedback{0};   ///< the lambda term L as it enters (after gating)
  double reflex{0};     ///< 0 or 1
  double golgi{0};      ///< the Golgi term G_F [-] (signed, before clipping)
  double external{0};
  double total{0};  ///< in [0, 1]
  /// The (delayed) fibre length [m] and speed [m/s] the feedback read: at
  /// t - delay for lambda and the hybrids, t - tau for the reflex (once it
  /// acts); the current ones otherwise.
  double l_CE_delayed{0}, v_CE_delayed{0};
  /// The tendon force the Golgi term read [N]: at t - golgi_delay_s (the
  /// current one without delay or without the term).
  double F_SEE_delayed{0};
};

/// The lambda term L of Eq. 4 (before gating and clipping).
double lambdaTerm(double kp, double kd_s, double l_del, double v_del, double lambda,
                  double dlambda, double l_CEopt);
inline double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

/// STIM at time t (schedules on the piece in force at t_active), from the
/// history (for delayed values) and the muscle's current sample; l_CEopt [m]
/// and F_max [N] scale the length and force feedback.
StimulationParts computeStimulation(const ControllerParameters& c, double t,
                                    double t_active, const MuscleHistory& history,
                                    const FibreSample& now, double l_CEopt, double F_max);

}  // namespace ehtm
