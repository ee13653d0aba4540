#include "control/delay_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/cubic_hermite.h"
#include "common/quartic_extension.h"
#include "control/controller.h"

namespace ehtm {
namespace {

TEST(DelayLine, RampIsReadExactlyAtTheDelayedTime) {
  DelayLine line;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(1e-4, 4e-3);
  double t = 0.0;
  for (int i = 0; i < 300; ++i, t += step(rng)) line.add({t, 0.1 + 0.5 * t, 0.5});
  for (double q = 0.01; q < t - 0.01; q += 0.0137) {
    EXPECT_NEAR(line.at(q).l_CE, 0.1 + 0.5 * q, 1e-15);
    EXPECT_NEAR(line.at(q).v_CE, 0.5, 1e-12);
  }
}

TEST(DelayLine, SineWithinTheCubicHermiteBounds) {
  DelayLine line;
  const double h = 2e-3, w = 2 * M_PI * 3.0;
  for (int i = 0; i <= 500; ++i)
    line.add({i * h, std::sin(w * i * h), w * std::cos(w * i * h)});
  // Cubic Hermite interpolation of f from f and f' at the samples:
  // |f - p| <= h^4/384 max|f''''| and |f' - p'| <= sqrt(3)/216 h^3 max|f''''|,
  // with max|f''''| = w^4 for this sine.
  const double w4 = w * w * w * w;
  const double bound_l = h * h * h * h * w4 / 384;
  const double bound_v = std::sqrt(3.0) / 216 * h * h * h * w4;
  double worst_l = 0, worst_v = 0;
  for (double q = 0.0; q <= 1.0; q += 1.7e-4) {
    worst_l = std::max(worst_l, std::fabs(line.at(q).l_CE - std::sin(w * q)));
    worst_v = std::max(worst_v, std::fabs(line.at(q).v_CE - w * std::cos(w * q)));
  }
  EXPECT_LE(worst_l, bound_l);
  EXPECT_GT(worst_l, 0.3 * bound_l);  // the bound is tight, the check is real
  EXPECT_LE(worst_v, bound_v);
  EXPECT_GT(worst_v, 0.3 * bound_v);
}

// A sample with the integrator's continuous extension of its step is read
// on that quartic (l_CE and its slope v_CE), one without on the cubic
// Hermite; both meet the samples and their slopes.
TEST(DelayLine, ReadsTheIntegratorsContinuousExtensionWhereTheSampleHasOne) {
  const double h = 0.004;
  FibreSample a{1.0, 0.10, -0.02}, b{1.0 + h, 0.0999, 0.01}, c{1.0 + 2 * h, 0.1001, 0.03};
  b.l_CE_extension = 3e-6;  // c has none
  DelayLine line;
  for (const FibreSample& x : {a, b, c}) line.add(x);
  for (double s : {0.0, 0.3, 0.7, 1.0}) {
    const QuarticExtension q(h, a.l_CE, a.v_CE, b.l_CE, b.v_CE, b.l_CE_extension);
    const FibreSample first = line.at(a.t + s * h);
    EXPECT_NEAR(first.l_CE, q.value(s), 1e-15) << s;
    EXPECT_NEAR(first.v_CE, q.slope(s), 1e-12) << s;
    const CubicHermite p(h, s);
    const FibreSample second = line.at(b.t + s * h);
    EXPECT_NEAR(second.l_CE, p.value(b.l_CE, b.v_CE, c.l_CE, c.v_CE), 1e-15) << s;
    EXPECT_NEAR(second.v_CE, p.slope(b.l_CE, b.v_CE, c.l_CE, c.v_CE), 1e-12) << s;
  }
  EXPECT_NEAR(line.at(b.t - 1e-12).v_CE, b.v_CE, 1e-9);  // continuous at the sample
}

TEST(DelayLine, NeverExtrapolates) {
  DelayLine line;
  line.add({0.0, 0.12, 0.0});
  line.add({0.01, 0.13, 1.0});
  EXPECT_DOUBLE_EQ(line.at(-0.5).l_CE,
                   0.12);  // before the first sample: the initial value
  EXPECT_DOUBLE_EQ(line.at(0.5).l_CE, 0.13);  // after the last: the last, not a trend
}

TEST(DelayLine, RecordedHistoryStaysBoundedAndKeepsWhatQueriesNeed) {
  ControllerParameters c;
  c.type = ControllerType::kLambda;
  c.lambda_m = PiecewiseLinear::constant(0.1);
  c.delay_s = 0.025;
  MuscleHistory h;
  std::mt19937 rng(11);
  const double h_min = 0.1 * kMaxStepPerDelay * c.delay_s;
  std::uniform_real_distribution<double> step(h_min, kMaxStepPerDelay * c.delay_s);
  double t = 0.0;
  std::size_t largest = 0;
  for (int i = 0; i < 100000; ++i, t += step(rng)) {
    recordSample(c, {t, 0.1 + 0.01 * std::sin(t), 0.0}, &h);
    largest = std::max(largest, h.line.size());
    if (t > c.delay_s) {
      ASSERT_LE(h.line.samples().front().t, t - c.delay_s);
    }
  }
  EXPECT_LE(largest,
            static_cast<std::size_t>((1 + kMaxStepPerDelay) * c.delay_s / h_min) + 2);
}

}  // namespace
}  // namespace ehtm
