#include "control/controller.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "common/input_error.h"

namespace ehtm {
namespace {

constexpr double kLopt = 0.1;
constexpr double kFmax = 1000.0;  // [N]

ControllerParameters lambdaController(double lambda) {
  ControllerParameters c;
  c.type = ControllerType::kLambda;
  c.lambda_m = PiecewiseLinear::constant(lambda);
  c.kp = 3.0;
  c.kd_s = 1.0;
  return c;
}

double stimAt(const ControllerParameters& c, double l, double v, double t = 1.0) {
  return computeStimulation(c, t, t, MuscleHistory{}, {t, l, v}, kLopt, kFmax).total;
}

TEST(LambdaController, ZeroAtTargetAndStill) {
  EXPECT_EQ(stimAt(lambdaController(0.1), 0.1, 0.0), 0.0);
}

TEST(LambdaController, ProportionalClippedAndDerivative) {
  const ControllerParameters c = lambdaController(0.1);
  for (double dl : {0.001, 0.005, 0.02}) {
    EXPECT_NEAR(stimAt(c, 0.1 + dl, 0.0), 3.0 * dl / kLopt, 1e-12);
  }
  EXPECT_EQ(stimAt(c, 0.2, 0.0), 1.0);   // clipped at 1
  EXPECT_EQ(stimAt(c, 0.09, 0.0), 0.0);  // clipped at 0
  // Derivative term: kd (v - dlambda) / l_CEopt with a known v_CE.
  EXPECT_NEAR(stimAt(c, 0.1, 0.004), 1.0 * 0.004 / kLopt, 1e-12);
  ControllerParameters ramp = lambdaController(0.1);
  ramp.lambda_m =
      PiecewiseLinear({{0.0, 0.1}, {2.0, 0.12}}, "lambda");  // dlambda = 0.01 m/s
  const double lambda1 = 0.11;
  EXPECT_NEAR(stimAt(ramp, lambda1 + 0.002, 0.015),
              (3.0 * 0.002 + 1.0 * (0.015 - 0.01)) / kLopt, 1e-12);
}

TEST(LambdaController, GatingActsOnlyWhileShorterThanTarget) {
  ControllerParameters c = lambdaController(0.1);
  // Shorter than lambda but lengthening fast: the term is positive.
  EXPECT_GT(stimAt(c, 0.099, 0.01), 0.0);
  c.feedback_only_when_stretched = true;  // umat41
  EXPECT_EQ(stimAt(c, 0.099, 0.01), 0.0);
  EXPECT_NEAR(stimAt(c, 0.101, 0.0), 0.03, 1e-12);
}

TEST(LambdaController, DelayZeroReadsTheCurrentValueAndDelayReadsTheHistory) {
  ControllerParameters c = lambdaController(0.1);
  MuscleHistory h;
  h.line.add({0.0, 0.1, 0.02});  // l_CE = 0.1 m + 0.02 m/s t
  h.line.add({0.5, 0.11, 0.02});
  // delay 0: the current sample, whatever the history says.
  EXPECT_NEAR(computeStimulation(c, 0.5, 0.5, h, {0.5, 0.102, 0.0}, kLopt, kFmax).total,
              0.06, 1e-12);
  // Reads l(0.25) = 0.105 m, v = 0.02 m/s from the line:
  // L = (3 * 0.005 + 1 s * 0.02 m/s) / 0.1 m.
  c.delay_s = 0.25;
  EXPECT_NEAR(computeStimulation(c, 0.5, 0.5, h, {0.5, 0.102, 0.0}, kLopt, kFmax).total,
              0.35, 1e-12);
}

// history_start: with `initial` a delayed lambda controller acts from t = 0
// on the resting sample; with `zero` (umat41's zero-filled ring buffer) its
// feedback is 0 until t = start + delay, and then the same as `initial`.
TEST(LambdaController, ZeroHistoryStartKeepsTheFeedbackOffForTheFirstDelay) {
  ControllerParameters c = lambdaController(0.09);
  c.delay_s = 0.02;
  const double t0 = 0.5;  // the run's start need not be 0
  ControllerParameters zero = c;
  zero.history_start = HistoryStart::kZero;
  MuscleHistory h;
  recordSample(c, {t0, 0.1, 0.0}, &h);  // at rest, stretched 1 cm beyond lambda
  const double expected = clamp01(3.0 * (0.1 - 0.09) / kLopt);
  for (double t : {t0, t0 + 0.005, t0 + 0.0199}) {
    recordSample(c, {t, 0.1, 0.0}, &h);
    EXPECT_DOUBLE_EQ(computeStimulation(c, t, t, h, {t, 0.1, 0.0}, kLopt, kFmax).total,
                     expected);
    EXPECT_EQ(computeStimulation(zero, t, t, h, {t, 0.1, 0.0}, kLopt, kFmax).total, 0.0)
        << t;
  }
  for (double t : {t0 + 0.02, t0 + 0.03}) {
    recordSample(c, {t, 0.1, 0.0}, &h);
    EXPECT_DOUBLE_EQ(computeStimulation(zero, t, t, h, {t, 0.1, 0.0}, kLopt, kFmax).total,
                     expected)
        << t;
  }
  // The open-loop part of a hybrid acts from the start.
  zero.type = ControllerType::kHybridKistemaker;
  zero.stim_open = PiecewiseLinear::constant(0.2);
  EXPECT_DOUBLE_EQ(
      computeStimulation(zero, t0, t0, h, {t0, 0.1, 0.0}, kLopt, kFmax).total, 0.2);
}

TEST(HybridControllers, DifferExactlyWhereTheLambdaTermIsNegative) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> open(0.0, 1.0), l(0.09, 0.11), v(-0.02, 0.02);
  ControllerParameters k = lambdaController(0.1), s = lambdaController(0.1);
  k.type = ControllerType::kHybridKistemaker;
  s.type = ControllerType::kHybridStandard;
  int negative = 0;
  for (int i = 0; i < 5000; ++i) {
    const double o = open(rng), li = l(rng), vi = v(rng);
    k.stim_open = s.stim_open = PiecewiseLinear::constant(o);
    const double L = lambdaTerm(3.0, 1.0, li, vi, 0.1, 0.0, kLopt);
    const double sk = stimAt(k, li, vi), ss = stimAt(s, li, vi);
    EXPECT_DOUBLE_EQ(sk, clamp01(o + L));
    EXPECT_DOUBLE_EQ(ss, clamp01(clamp01(o) + clamp01(L)));
    if (L >= 0) {
      EXPECT_EQ(sk, ss);
    } else {
      ++negative;
      EXPECT_EQ(ss, o);  // the standard hybrid cannot inhibit
      if (o > 0) {
        EXPECT_LT(sk, ss);
      }
    }
  }
  EXPECT_GT(negative, 1000);
}

TEST(ReflexController, InactiveBeforeStartPlusDelayThenBangBang) {
  ControllerParameters c;
  c.type = ControllerType::kReflex;
  c.omega = 0.03;
  c.t_contr_s = 0.2;
  c.tau_s = 0.02;
  MuscleHistory h;
  recordSample(c, {0.0, 0.1, 0.0}, &h);
  recordSample(c, {0.2, 0.1, 0.0}, &h);  // reference at t_contr
  ASSERT_TRUE(h.reference_set);
  EXPECT_DOUBLE_EQ(h.l_CEref, 0.1);
  recordSample(c, {0.21, 0.105, 0.0}, &h);
  recordSample(c, {0.215, 0.11, 0.0}, &h);
  // Before t_contr + tau nothing fires, however stretched the fibre is now.
  EXPECT_EQ(computeStimulation(c, 0.219, 0.2, h, {0.219, 0.2, 0.0}, kLopt, kFmax).reflex,
            0.0);
  // At t = 0.23 the strain 20 ms ago (l(0.21) = 0.105, 5 %) exceeds 3 %.
  EXPECT_EQ(computeStimulation(c, 0.23, 0.2, h, {0.23, 0.2, 0.0}, kLopt, kFmax).total,
            1.0);
  c.omega = 0.06;  // 5 % does not pass 6 %
  EXPECT_EQ(computeStimulation(c, 0.23, 0.2, h, {0.23, 0.2, 0.0}, kLopt, kFmax).total,
            0.0);
}

TEST(Controllers, ExternalInputIsAddedAndTheSumClipped) {
  ControllerParameters c;
  c.stim_open = PiecewiseLinear::constant(0.7);
  c.external = PiecewiseLinear::constant(0.2);
  StimulationParts p =
      computeStimulation(c, 0.5, 0.5, MuscleHistory{}, {0.5, 0.1, 0}, kLopt, kFmax);
  EXPECT_DOUBLE_EQ(p.total, 0.9);
  EXPECT_DOUBLE_EQ(p.external, 0.2);
  c.external = PiecewiseLinear::constant(0.6);
  EXPECT_DOUBLE_EQ(
      computeStimulation(c, 0.5, 0.5, MuscleHistory{}, {0.5, 0.1, 0}, kLopt, kFmax).total,
      1.0);
}

std::string errorOf(const ControllerParameters& c) {
  try {
    validate(c, "p.json: muscle BILH");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Controllers, BadValuesNameTheField) {
  ControllerParameters c = lambdaController(0.1);
  c.delay_s = -0.01;
  EXPECT_NE(errorOf(c).find("field 'delay_s' = -0.01"), std::string::npos) << errorOf(c);
  c = lambdaController(0.1);
  c.kp = std::nan("");
  EXPECT_NE(errorOf(c).find("field 'kp'"), std::string::npos);
  c = lambdaController(0.1);
  c.omega = -1;
  EXPECT_NE(errorOf(c).find("field 'omega'"), std::string::npos);
  c = lambdaController(-0.1);
  EXPECT_NE(errorOf(c).find("field 'lambda_m'"), std::string::npos);
  EXPECT_EQ(errorOf(lambdaController(0.1)), "");
}

}  // namespace
}  // namespace ehtm

namespace ehtm {
namespace {

ControllerParameters golgiOnAlpha(double stim, double gain, double delay_s,
                                  double reference) {
  ControllerParameters c;
  c.stim_open = PiecewiseLinear::constant(stim);
  c.golgi_gain = gain;
  c.golgi_delay_s = delay_s;
  c.golgi_reference = reference;
  return c;
}

// G_F = G (F_SEE / F_max - F_ref), added to the internal STIM before clipping.
TEST(GolgiTerm, IsTheGainTimesTheForceAboveTheReference) {
  const ControllerParameters c = golgiOnAlpha(0.3, -0.5, 0.0, 0.1);
  const StimulationParts s = computeStimulation(c, 0.5, 0.5, MuscleHistory{},
                                                {0.5, 0.1, 0.0, 400.0}, kLopt, kFmax);
  EXPECT_DOUBLE_EQ(s.golgi, -0.5 * (0.4 - 0.1));
  EXPECT_DOUBLE_EQ(s.total, 0.3 - 0.15);
  EXPECT_EQ(s.F_SEE_delayed, 400.0);
  // At the reference force the term vanishes; without a gain it is off.
  EXPECT_EQ(computeStimulation(c, 0.5, 0.5, MuscleHistory{}, {0.5, 0.1, 0.0, 100.0},
                               kLopt, kFmax)
                .golgi,
            0.0);
  EXPECT_FALSE(usesGolgi(golgiOnAlpha(0.3, 0.0, 0.02, 0.1)));
  EXPECT_FALSE(needsHistory(golgiOnAlpha(0.3, 0.0, 0.02, 0.1)));
  EXPECT_TRUE(needsHistory(golgiOnAlpha(0.3, 1.0, 0.02, 0.1)));
}

TEST(GolgiTerm, IsClippedOnlyInTheTotal) {
  // Excitatory: 0.8 + 2 (0.9 - 0) = 2.6 -> 1; inhibitory: 0.2 - 2 (0.9) -> 0.
  const FibreSample now{0.5, 0.1, 0.0, 900.0};
  const StimulationParts up = computeStimulation(golgiOnAlpha(0.8, 2.0, 0.0, 0.0), 0.5,
                                                 0.5, MuscleHistory{}, now, kLopt, kFmax);
  EXPECT_DOUBLE_EQ(up.golgi, 1.8);
  EXPECT_EQ(up.total, 1.0);
  const StimulationParts down = computeStimulation(
      golgiOnAlpha(0.2, -2.0, 0.0, 0.0), 0.5, 0.5, MuscleHistory{}, now, kLopt, kFmax);
  EXPECT_DOUBLE_EQ(down.golgi, -1.8);
  EXPECT_EQ(down.total, 0.0);
  // On a lambda controller too: clamp01(clamp01(L) + G_F).
  ControllerParameters l = lambdaController(0.1);
  l.golgi_gain = 0.5;
  const StimulationParts s = computeStimulation(l, 0.5, 0.5, MuscleHistory{},
                                                {0.5, 0.11, 0.0, 200.0}, kLopt, kFmax);
  EXPECT_DOUBLE_EQ(s.total, clamp01(clamp01(0.3) + 0.1));
}

// The delayed tendon force is the recorded one delay ago (linear between
// samples); with history_start zero the term is 0 until t = start + delay.
TEST(GolgiTerm, ReadsTheTendonForceOneDelayAgo) {
  ControllerParameters c = golgiOnAlpha(0.0, 1.0, 0.02, 0.0);
  MuscleHistory h;
  for (int k = 0; k <= 70; ++k) {  // queries reach back one delay from 70 ms
    const double t = 0.001 * k;
    // A force step at 0.05 s: 100 N before, 500 N from then on.
    recordSample(c, {t, 0.1, 0.0, t < 0.05 - 1e-12 ? 100.0 : 500.0}, &h);
  }
  const FibreSample now{0.07, 0.1, 0.0, 500.0};
  EXPECT_DOUBLE_EQ(computeStimulation(c, 0.069, 0.069, h, now, kLopt, kFmax).golgi, 0.1);
  EXPECT_DOUBLE_EQ(computeStimulation(c, 0.0695, 0.0695, h, now, kLopt, kFmax).golgi,
                   0.3);  // halfway between the samples at 49 and 50 ms
  EXPECT_DOUBLE_EQ(computeStimulation(c, 0.07, 0.07, h, now, kLopt, kFmax).golgi, 0.5);
  c.history_start = HistoryStart::kZero;
  MuscleHistory z;
  recordSample(c, {0.0, 0.1, 0.0, 300.0}, &z);
  EXPECT_EQ(
      computeStimulation(c, 0.019, 0.019, z, {0.019, 0.1, 0, 300}, kLopt, kFmax).golgi,
      0.0);
  EXPECT_DOUBLE_EQ(
      computeStimulation(c, 0.02, 0.02, z, {0.02, 0.1, 0, 300}, kLopt, kFmax).golgi, 0.3);
}

TEST(GolgiTerm, BadSettingsNameTheField) {
  for (const char* bad : {R"({"type": "alpha", "golgi_delay_s": -0.01})",
                          R"({"type": "alpha", "golgi_delay_s": 1e-5})",
                          R"({"type": "alpha", "golgi_reference": -1})",
                          R"({"type": "alpha", "golgi_gain": "high"})"}) {
    try {
      const ControllerParameters c =
          controllerTable().read(nlohmann::json::parse(bad), "ctl.json");
      validate(c, "ctl.json");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("golgi_"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ehtm
