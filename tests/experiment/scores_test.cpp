#include "experiment/scores.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ehtm {
namespace {

Signal sampled(double (*f)(double), double t0, double t1, double dt) {
  Signal s;
  for (long k = 0; k <= std::lround((t1 - t0) / dt); ++k) {
    s.t.push_back(t0 + k * dt);
    s.value.push_back(f(t0 + k * dt));
  }
  return s;
}

TEST(Scores, MeanSquaredErrorOfAConstantOffsetAndOfARamp) {
  const Signal a = sampled([](double t) { return std::sin(t); }, 0, 3, 1e-3);
  const Signal b = sampled([](double t) { return std::sin(t) + 2.0; }, 0, 3, 1e-3);
  EXPECT_NEAR(meanSquaredError(a, b, 0, 3, 1e-3), 4.0, 1e-12);
  // (t - 0)^2 averaged over a uniform grid on [0, 3]: (1/(n+1)) sum (k dt)^2.
  const Signal ramp = sampled([](double t) { return t; }, 0, 3, 1e-3);
  const Signal zero = sampled([](double) { return 0.0; }, 0, 3, 1e-3);
  const double n = 3000, dt = 1e-3;
  const double expected = dt * dt * n * (n + 1) * (2 * n + 1) / 6 / (n + 1);
  EXPECT_NEAR(meanSquaredError(ramp, zero, 0, 3, 1e-3), expected, 1e-9);
}

TEST(Scores, PeakAbsWithinAWindow) {
  const Signal v =
      sampled([](double t) { return -5.0 * std::sin(M_PI * t); }, 0, 2, 1e-3);
  EXPECT_NEAR(peakAbs(v, 0, 1), 5.0, 1e-9);  // at t = 0.5 (a negative extreme)
  EXPECT_NEAR(peakAbs(v, 0, 0.25), 5.0 * std::sin(M_PI * 0.25), 1e-9);
}

TEST(Scores, SettlingTimeOfAnExponentialApproach) {
  // 10 exp(-t / 0.2) enters the 2-unit band at 0.2 ln 5 and stays.
  const Signal x =
      sampled([](double t) { return 10.0 * std::exp(-t / 0.2); }, 0, 2, 1e-4);
  EXPECT_NEAR(settlingTime(x, 0.0, 2.0, 0.0, 2.0), 0.2 * std::log(5.0), 1e-4);
  // A signal that leaves the band again settles only after its last exit.
  const Signal y =
      sampled([](double t) { return t < 0.5 ? 0.0 : (t < 0.6 ? 5.0 : 0.0); }, 0, 1, 1e-3);
  EXPECT_NEAR(settlingTime(y, 0.0, 1.0, 0.0, 1.0), 0.6, 1e-9);
  // Never inside: -1.
  EXPECT_LT(settlingTime(x, 50.0, 1.0, 0.0, 2.0), 0.0);
}

TEST(Scores, CalmMeasuresFindARingingsFrequencyOnASlowRise) {
  // A plateau approached slowly, plus a 40 Hz ringing of amplitude 0.01.
  const Signal x = sampled(
      [](double t) {
        return 10.0 * (1 - std::exp(-t / 0.3)) + 0.01 * std::sin(2 * M_PI * 40 * t);
      },
      0, 1, 5e-4);
  const CalmMeasures m = calmMeasures(x, 0.3, 0.7, 0.1);
  EXPECT_NEAR(m.dominant_frequency_Hz, 40.0, 0.5);
  // A moving average over T = 41 samples (20.5 ms) keeps sin(pi f T)/(pi f T)
  // = 0.208 of a 40 Hz sine, so the residual's peak to peak is 0.02 (1 - 0.208)
  // = 0.0158; the slow rise adds almost nothing.
  EXPECT_NEAR(m.ringing_peak_to_peak, 0.02 * (1 - 0.208), 5e-4);
  EXPECT_GT(m.ripple_peak_to_peak, 0.3);  // the slow rise is in the plain ripple
  const CalmMeasures flat =
      calmMeasures(sampled([](double) { return 5.0; }, 0, 1, 5e-4), 0.3, 0.7, 0.1);
  EXPECT_EQ(flat.ringing_peak_to_peak, 0.0);
  EXPECT_EQ(flat.dominant_frequency_Hz, 0.0);
  EXPECT_DOUBLE_EQ(flat.plateau, 5.0);
}

}  // namespace
}  // namespace ehtm
