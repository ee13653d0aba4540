#include "control/controller.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"

namespace ehtm {

const EnumNames<ControllerType>& controllerTypeNames() {
  static const EnumNames<ControllerType> names{
      {"alpha", ControllerType::kAlpha},
      {"lambda", ControllerType::kLambda},
      {"hybrid_kistemaker", ControllerType::kHybridKistemaker},
      {"hybrid_standard", ControllerType::kHybridStandard},
      {"reflex", ControllerType::kReflex}};
  return names;
}

const char* controllerTypeName(ControllerType type) {
  return controllerTypeNames().name(type);
}

const EnumNames<HistoryStart>& historyStartNames() {
  static const EnumNames<HistoryStart> names{{"initial", HistoryStart::kInitial},
                                             {"zero", HistoryStart::kZero}};
  return names;
}

const FieldTable<ControllerParameters>& controllerTable() {
  using C = ControllerParameters;
  static const FieldTable<C> table = [] {
    FieldTable<C> t("Controller",
                    "One entry of a protocol's `controllers` (control/controller.h, the "
                    "paper's Eqs. 3-9). Schedules are numbers or \"t:v,...\" strings.");
    t.choice(
         "type", &C::type, controllerTypeNames(),
         "alpha (Eq. 3), lambda (Eq. 4), hybrids (Eqs. 5, 6), stretch reflex (Eqs. 7-9)")
        .required()
        .schedule("stim_open", &C::stim_open, "-", Range::unitClosed(),
                  "open-loop stimulation STIM_open(t)")
        .schedule(
            "lambda_m", &C::lambda_m, "m", Range::any(),
            "target fibre length lambda(t), > 0 (required by lambda and the hybrids)")
        .number("kp", &C::kp, "-", Range::any(), "position gain of Eq. 4")
        .number("kd_s", &C::kd_s, "s", Range::any(), "speed gain of Eq. 4")
        .number("delay_s", &C::delay_s, "s", Range::nonNegative(),
                "neural delay of the length feedback: 0 or at least 0.001")
        .boolean("feedback_only_when_stretched", &C::feedback_only_when_stretched,
                 "umat41's gating: L acts only while l_del > lambda")
        .choice("history_start", &C::history_start, historyStartNames(),
                "the delay line before the first sample: initial (at rest there) or zero "
                "(umat41: L = 0 until t = delay)")
        .number("omega", &C::omega, "-", Range::nonNegative(), "reflex strain threshold")
        .number("t_contr_s", &C::t_contr_s, "s", Range::any(),
                "reflex start, where l_CEref is taken")
        .number("tau_s", &C::tau_s, "s", Range::nonNegative(),
                "reflex delay: 0 or at least 0.001")
        .boolean("reflex_hold_while_stretched", &C::reflex_hold_while_stretched,
                 "umat41's latch: the reflex stays on while stretched")
        .schedule("external", &C::external, "-", Range::unitClosed(),
                  "input of a higher control layer, added before clipping")
        .number("golgi_gain", &C::golgi_gain, "-", Range::any(),
                "Golgi tendon organ gain G: G (F_SEE(t - golgi_delay_s) / F_max - "
                "golgi_reference) is added before clipping; > 0 excitatory (positive "
                "force feedback), < 0 inhibitory (autogenic inhibition), 0 off")
        .number("golgi_delay_s", &C::golgi_delay_s, "s", Range::nonNegative(),
                "delay of the tendon force feedback: 0 or at least 0.001")
        .number("golgi_reference", &C::golgi_reference, "-", Range::from(0, 10),
                "F_ref: the tendon force / F_max at which the Golgi term is 0");
    return t;
  }();
  return table;
}

namespace {

bool usesOpenLoop(ControllerType t) {
  return t == ControllerType::kAlpha || t == ControllerType::kHybridKistemaker ||
         t == ControllerType::kHybridStandard;
}
bool usesLambda(ControllerType t) {
  return t == ControllerType::kLambda || t == ControllerType::kHybridKistemaker ||
         t == ControllerType::kHybridStandard;
}

}  // namespace

void checkDelay(const std::string& context, const std::string& field, double delay_s) {
  if (delay_s > 0 && delay_s < kMinDelay_s) {
    throw outOfRange(context, field, delay_s,
                     "0 or [" + formatNumber(kMinDelay_s) +
                         ", inf) s (the step is limited to the delay)");
  }
}

void validate(const ControllerParameters& c, const std::string& context) {
  const std::string ctx = context + " (" + controllerTypeName(c.type) + " controller)";
  controllerTable().validate(c, ctx);
  checkDelay(ctx, "delay_s", c.delay_s);
  checkDelay(ctx, "tau_s", c.tau_s);
  checkDelay(ctx, "golgi_delay_s", c.golgi_delay_s);
  if (usesLambda(c.type) && !(c.lambda_m.minValue() > 0.0)) {
    throw outOfRange(ctx, "lambda_m", c.lambda_m.minValue(), "(0, inf) m");
  }
}

bool usesGolgi(const ControllerParameters& c) {
  return c.golgi_gain != 0.0;
}

double historyDelay(const ControllerParameters& c) {
  double d = 0.0;
  if (usesLambda(c.type)) d = std::max(d, c.delay_s);
  if (c.type == ControllerType::kReflex) d = std::max(d, c.tau_s);
  if (usesGolgi(c)) d = std::max(d, c.golgi_delay_s);
  return d;
}

bool needsHistory(const ControllerParameters& c) {
  return (usesLambda(c.type) && c.delay_s > 0.0) || c.type == ControllerType::kReflex ||
         (usesGolgi(c) && c.golgi_delay_s > 0.0);
}

std::vector<double> controllerBreakpoints(const ControllerParameters& c) {
  std::vector<double> t;
  for (const PiecewiseLinear* curve : {&c.stim_open, &c.lambda_m, &c.external}) {
    const auto b = curve->breakpoints();
    t.insert(t.end(), b.begin(), b.end());
  }
  if (c.type == ControllerType::kReflex) {
    t.push_back(c.t_contr_s);
    t.push_back(c.t_contr_s + c.tau_s);
  }
  return t;
}

double lambdaTerm(double kp, double kd_s, double l_del, double v_del, double lambda,
                  double dlambda, double l_CEopt) {
  return (kp * (l_del - lambda) + kd_s * (v_del - dlambda)) / l_CEopt;
}

namespace {

double reflexStrain(const ControllerParameters& c, double t, const MuscleHistory& h,
                    const FibreSample& now) {
  const double l_ref = h.reference_set ? h.l_CEref : h.line.at(c.t_contr_s).l_CE;
  const double l_del = c.tau_s > 0.0 ? h.line.at(t - c.tau_s).l_CE : now.l_CE;
  return (l_del - l_ref) / l_ref;
}

bool reflexFires(const ControllerParameters& c, double eps, bool was_on) {
  return eps > c.omega || (c.reflex_hold_while_stretched && was_on && eps >= 0.0);
}

// umat41's zero-filled ring buffer: no delayed signal before the first sample.
bool beforeHistory(const ControllerParameters& c, double delay_s, double t,
                   const MuscleHistory& h) {
  return delay_s > 0.0 && c.history_start == HistoryStart::kZero &&
         t - delay_s < h.t_start;
}

}  // namespace

void recordSample(const ControllerParameters& c, const FibreSample& now,
                  MuscleHistory* h) {
  if (h->line.empty()) h->t_start = now.t;
  h->line.add(now);
  if (c.type == ControllerType::kReflex) {
    if (!h->reference_set && now.t >= c.t_contr_s) {
      h->l_CEref = h->line.at(c.t_contr_s).l_CE;
      h->reference_set = true;
    }
    h->reflex_on = now.t >= c.t_contr_s + c.tau_s &&
                   reflexFires(c, reflexStrain(c, now.t, *h, now), h->reflex_on);
  }
  // Future queries reach back to at most (now - delay); keep a step's margin
  // (steps are at most kMaxStepPerDelay delays long).
  h->line.dropBefore(now.t - (1.0 + kMaxStepPerDelay) * historyDelay(c));
}

StimulationParts computeStimulation(const ControllerParameters& c, double t,
                                    double t_active, const MuscleHistory& h,
                                    const FibreSample& now, double l_CEopt,
                                    double F_max) {
  StimulationParts s;
  s.l_CE_delayed = now.l_CE;
  s.v_CE_delayed = now.v_CE;
  s.F_SEE_delayed = now.F_SEE;
  double internal = 0.0;
  if (usesOpenLoop(c.type)) s.open_loop = clamp01(c.stim_open.valueOnPiece(t_active, t));
  if (usesLambda(c.type)) {
    const FibreSample del = c.delay_s > 0.0 ? h.line.at(t - c.delay_s) : now;
    s.l_CE_delayed = del.l_CE;
    s.v_CE_delayed = del.v_CE;
    const double lambda = c.lambda_m.valueOnPiece(t_active, t);
    const double dlambda = c.lambda_m.slopeOnPiece(t_active, t);
    const bool before_history = beforeHistory(c, c.delay_s, t, h);
    const bool gated =
        before_history || (c.feedback_only_when_stretched && !(del.l_CE > lambda));
    s.feedback =
        gated ? 0.0
              : lambdaTerm(c.kp, c.kd_s, del.l_CE, del.v_CE, lambda, dlambda, l_CEopt);
  }
  switch (c.type) {
    case ControllerType::kAlpha:
      internal = s.open_loop;
      break;
    case ControllerType::kLambda:
      internal = clamp01(s.feedback);
      break;
    case ControllerType::kHybridKistemaker:
      internal = clamp01(s.open_loop + s.feedback);
      break;
    case ControllerType::kHybridStandard:
      internal = clamp01(s.open_loop + clamp01(s.feedback));
      break;
    case ControllerType::kReflex:
      if (t >= c.t_contr_s + c.tau_s) {
        const FibreSample del = c.tau_s > 0.0 ? h.line.at(t - c.tau_s) : now;
        s.l_CE_delayed = del.l_CE;
        s.v_CE_delayed = del.v_CE;
        s.reflex = reflexFires(c, reflexStrain(c, t, h, now), h.reflex_on) ? 1.0 : 0.0;
      }
      internal = s.reflex;
      break;
  }
  if (usesGolgi(c)) {
    if (c.golgi_delay_s > 0.0) s.F_SEE_delayed = h.line.at(t - c.golgi_delay_s).F_SEE;
    s.golgi = beforeHistory(c, c.golgi_delay_s, t, h)
                  ? 0.0
                  : c.golgi_gain * (s.F_SEE_delayed / F_max - c.golgi_reference);
  }
  s.external = c.external.valueOnPiece(t_active, t);
  s.total = clamp01(internal + s.golgi + s.external);
  return s;
}

}  // namespace ehtm
