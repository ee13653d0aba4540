// lib/ode alone: the Dormand-Prince 5(4) method on problems with known
// solutions. Its order under fixed steps, the global error's proportionality
// to the accuracy, first same as last (the last stage is f at the step's
// end), the stability limit on a stiff system, the step limit, and a
// failure where f cannot be evaluated.

#include "ode/dormand_prince.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/quartic_extension.h"
#include "ode_test_problems.h"

namespace ehtm {
namespace {

using test::integrate;
using test::maxError;

// y' = y cos t, y(0) = 1: y = exp(sin t) (smooth, non-autonomous). It
// remembers each evaluation's point and result.
class ExpSin : public OdeRightHandSide {
 public:
  bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    ydot[0] = y[0] * std::cos(t);
    last_t = t;
    last_y = y;
    last_f = ydot;
    ++evaluations;
    return true;
  }
  static double exact(double t) { return std::exp(std::sin(t)); }
  double last_t{};
  Eigen::VectorXd last_y, last_f;
  long evaluations{};
};

Eigen::VectorXd one(double v) {
  return Eigen::VectorXd::Constant(1, v);
}

OdeOptions fixedStep(double h) {
  OdeOptions o;
  o.fixed_step_s = h;
  return o;
}

// Each error at a halved step is 2^5 = 32 times smaller (order 5 at the end
// of an interval, or order 4 inside one step).
void expectEachHalvingCutsBy32(const std::vector<double>& errors,
                               const std::string& what) {
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    EXPECT_GT(ratio, 24.0) << what << i;
    EXPECT_LT(ratio, 40.0) << what << i;
  }
}

TEST(DormandPrince, ConvergesAtOrderFiveUnderFixedSteps) {
  std::vector<double> errors;
  for (double h : {0.1, 0.05, 0.025}) {
    ExpSin rhs;
    DormandPrince method(1, fixedStep(h));
    const Eigen::VectorXd y = integrate(rhs, method, one(1.0), 4.0);
    errors.push_back(std::fabs(y[0] - ExpSin::exact(4.0)));
  }
  expectEachHalvingCutsBy32(errors, "halving ");
}

TEST(DormandPrince, GlobalErrorFollowsTheAccuracy) {
  double previous_error = 0;
  long previous_steps = 0;
  for (double accuracy : {1e-4, 1e-6, 1e-8}) {
    SCOPED_TRACE(accuracy);
    ExpSin rhs;
    OdeOptions o;
    o.accuracy = accuracy;
    DormandPrince method(1, o);
    double worst = 0;
    integrate(rhs, method, one(1.0), 30.0, [&](double t, const Eigen::VectorXd& y) {
      worst = std::max(worst, std::fabs(y[0] - ExpSin::exact(t)));
    });
    // The accuracy bounds each step's error (relative to y, which stays
    // within [1/e, e]); over 30 s (about five periods of sin t) they add up
    // to a few times the accuracy.
    EXPECT_LT(worst, 20 * accuracy);
    if (previous_error > 0) {
      // A 100 times tighter accuracy: an error close to 100 times smaller,
      // with about 100^(1/5) = 2.5 times the steps.
      EXPECT_LT(worst, previous_error / 40);
      const double steps_ratio =
          static_cast<double>(method.counts().steps) / previous_steps;
      EXPECT_GT(steps_ratio, 1.8);
      EXPECT_LT(steps_ratio, 3.5);
    }
    previous_error = worst;
    previous_steps = method.counts().steps;
  }
}

TEST(DormandPrince, ItsLastStageIsTheDerivativeAtTheStepsEnd) {
  ExpSin rhs;
  OdeOptions o;
  o.accuracy = 1e-7;
  DormandPrince method(1, o);
  Eigen::VectorXd y = one(1.0), f(1), y_new(1);
  double t = 0;
  rhs.derivative(t, y, f);
  const long start_evaluations = rhs.evaluations;
  while (t < 3.0) {
    t = method.step(rhs, t, y, f, 3.0, y_new);
    // The method's last call of f was at the new point, and it hands that f on.
    EXPECT_EQ(rhs.last_t, t);
    EXPECT_EQ(rhs.last_y[0], y_new[0]);
    ASSERT_NE(method.derivativeAtEnd(), nullptr);
    EXPECT_EQ((*method.derivativeAtEnd())[0], rhs.last_f[0]);
    y = y_new;
    f = *method.derivativeAtEnd();
  }
  // Six evaluations per attempt, none for the steps' first stages.
  const OdeCounts& c = method.counts();
  EXPECT_EQ(rhs.evaluations - start_evaluations, 6 * (c.steps + c.rejections));
  EXPECT_EQ(c.evaluations, 6 * (c.steps + c.rejections));
}

// Its continuous extension (Shampine's, order 4): inside one step its error
// against the exact solution falls as h^5 (at points where the error's
// leading term does not nearly vanish for this problem: at s = 0.25 it
// does); the step's end is met exactly.
TEST(DormandPrince, ItsContinuousExtensionIsOfOrderFourInsideAStep) {
  const double t0 = 0.3;
  for (double s : {0.5, 0.8}) {
    std::vector<double> errors;
    for (double h : {0.2, 0.1, 0.05}) {
      ExpSin rhs;
      DormandPrince method(1, fixedStep(h));
      const Eigen::VectorXd y = one(ExpSin::exact(t0));
      Eigen::VectorXd f(1), y_new(1);
      rhs.derivative(t0, y, f);
      method.step(rhs, t0, y, f, t0 + h, y_new);
      ASSERT_NE(method.continuousExtensionTerm(), nullptr);
      const QuarticExtension q(h, y[0], f[0], y_new[0], (*method.derivativeAtEnd())[0],
                               (*method.continuousExtensionTerm())[0]);
      EXPECT_EQ(q.value(1), y_new[0]);
      errors.push_back(std::fabs(q.value(s) - ExpSin::exact(t0 + s * h)));
    }
    expectEachHalvingCutsBy32(errors, "s " + std::to_string(s) + ", halving ");
  }
}

TEST(DormandPrince, StaysStableOnAStiffSystemAtTheEdgeOfItsStabilityRegion) {
  // Eigenvalues to -1e4 1/s: an explicit method is stable for h |lambda| up
  // to about 3.3, so it needs at least 0.2 s * 1e4 / 3.3 = 600 steps over
  // 0.2 s however loose the accuracy, and stays accurate with them.
  test::StiffLinear rhs;
  const Eigen::Vector3d y0(1.0, -2.0, 0.5);
  OdeOptions o;
  o.accuracy = 1e-4;
  DormandPrince method(3, o);
  const Eigen::VectorXd y = integrate(rhs, method, y0, 0.2);
  EXPECT_LT(maxError(y, rhs.exact(0.2, y0)), 1e-3);
  EXPECT_GT(method.counts().steps, 550);
  EXPECT_LT(method.counts().steps, 3000);
}

TEST(DormandPrince, KeepsTheLargestStepAndEndsExactlyWhereAsked) {
  ExpSin rhs;
  OdeOptions o;
  o.accuracy = 1e-3;  // loose: the limit sets the step
  o.max_step_s = 0.01;
  DormandPrince method(1, o);
  double previous = 0;
  integrate(rhs, method, one(1.0), 0.995, [&](double t, const Eigen::VectorXd&) {
    EXPECT_LE(t - previous, 0.01 * (1 + 1e-12));
    previous = t;
  });
  EXPECT_EQ(previous, 0.995);
}

// A fixed step must not leave a step of rounding size before the end (a
// breakpoint that the summed times miss by a few ulps).
TEST(DormandPrince, AFixedStepTakesARoundingSizedRemainderAlong) {
  ExpSin rhs;
  OdeOptions o;
  o.fixed_step_s = 1e-3;
  DormandPrince method(1, o);
  const double t_end = 2e-3 * (1 + 1e-11);
  double last = 0;
  const Eigen::VectorXd y = integrate(
      rhs, method, one(1.0), t_end, [&](double t, const Eigen::VectorXd&) { last = t; });
  EXPECT_EQ(last, t_end);
  EXPECT_EQ(method.counts().steps, 2);
  EXPECT_NEAR(y[0], ExpSin::exact(t_end), 1e-12);
}

TEST(DormandPrince, FailsWithAStepFailureWhereTheRightHandSideCannotBeEvaluated) {
  DormandPrince method(1, OdeOptions{});
  test::expectStepFailureBeforeTheUnevaluableTime(method, 1e-6);
}

}  // namespace
}  // namespace ehtm
