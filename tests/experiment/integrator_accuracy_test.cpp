// The default integrator settings and the project's methods against a tight
// reference on the Kistemaker protocol, and the output interval's
// independence.

#include <gtest/gtest.h>

#include "arm_fixtures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "experiment/kistemaker_study.h"

namespace ehtm {
namespace {

struct Fixture {
  ArmModel model = test::femaleArm();
  KistemakerProtocol protocol = readKistemakerProtocol(
      test::sourcePath("experiments/kistemaker2006/protocol.json"));
  EquilibriumSet eps;
  Fixture() {
    SearchOptions s;
    s.quiet = true;
    s.starts = 2;
    eps = findEquilibria(model, protocol.equilibriumAngles(), s).eps;
  }
};

double largestAngleDifference(const KistemakerRun& a, const KistemakerRun& b) {
  EXPECT_EQ(a.angle_deg.t.size(), b.angle_deg.t.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.angle_deg.t.size() && i < b.angle_deg.t.size(); ++i)
    worst = std::max(worst, std::fabs(a.angle_deg.value[i] - b.angle_deg.value[i]));
  return worst;
}

KistemakerProtocol tightReference(const KistemakerProtocol& p) {
  KistemakerProtocol tight = p;
  tight.integrator.kind = IntegratorKind::kRungeKuttaMerson;
  tight.integrator.accuracy = 1e-9;
  return tight;
}

// The default settings (dormand_prince at 2e-6, or 5e-7 where a controller
// feeds back through the delay) against rk_merson at 1e-9, on the rows where
// the error is largest (docs/performance.md: the lambda row's sustained
// oscillation with the delay) and on the paper's two others: within 0.01 deg
// without delay and 0.02 deg with a 25 ms delay, the documented bounds, for
// fewer evaluations than the reference. The alpha row reads no delayed
// signal, so the delay leaves it at the looser default.
TEST(IntegratorAccuracy, DefaultSettingsStayWithinTheDocumentedErrorOfATightRun) {
  const Fixture f;
  EXPECT_EQ(f.protocol.integrator.kind, IntegratorSettings{}.kind);
  EXPECT_EQ(f.protocol.integrator.accuracy, IntegratorSettings{}.accuracy);
  for (double delay : {0.0, 0.025}) {
    KistemakerProtocol p = f.protocol;
    p.delay_s = delay;
    for (ControllerType type : {ControllerType::kAlpha, ControllerType::kLambda,
                                ControllerType::kHybridKistemaker}) {
      SCOPED_TRACE(std::string(controllerTypeName(type)) + ", delay " + std::to_string(delay));
      const KistemakerRun run = runKistemaker(f.model, f.eps, type, p, {});
      const KistemakerRun reference = runKistemaker(f.model, f.eps, type, tightReference(p), {});
      ASSERT_FALSE(run.stats.failed) << run.stats.failure;
      EXPECT_EQ(run.stats.accuracy, delay > 0 && type != ControllerType::kAlpha
                                        ? IntegratorSettings::kDefaultDelayedAccuracy
                                        : IntegratorSettings::kDefaultAccuracy);
      EXPECT_EQ(reference.stats.accuracy, 1e-9);
      EXPECT_LT(largestAngleDifference(run, reference), delay > 0 ? 0.02 : 0.01);
      EXPECT_LT(run.stats.realizations, reference.stats.realizations);
    }
  }
}

// The error-controlled methods at accuracy 1e-5 (the default before issue 25)
// against the rk_merson 1e-9 reference on the hybrid protocol, through both
// switches and the unlocking of the elbow: within 0.01 deg. With a 25 ms
// delay (trial stages read only the accepted history) the delayed loop's
// phase drifts with every method's local errors, by an amount that depends
// on the equilibria (docs/performance.md: up to 0.18 deg at 1e-5 over every
// row): within 0.2 deg, and the error follows the tolerance, at least halved
// at ten times the accuracy.
TEST(IntegratorAccuracy, TheProjectsMethodsStayWithinTheDocumentedErrorOfATightRun) {
  const Fixture f;
  for (double delay : {0.0, 0.025}) {
    KistemakerProtocol p = f.protocol;
    p.delay_s = delay;
    p.integrator.accuracy = 1e-5;
    const KistemakerRun reference = runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker,
                                                  tightReference(p), {});
    for (IntegratorKind kind :
         {IntegratorKind::kRungeKuttaMerson, IntegratorKind::kRosenbrockW,
          IntegratorKind::kDormandPrince}) {
      SCOPED_TRACE(integratorName(kind));
      p.integrator.kind = kind;
      p.integrator.accuracy = 1e-5;
      const KistemakerRun run =
          runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, p, {});
      ASSERT_FALSE(run.stats.failed) << run.stats.failure;
      const double error = largestAngleDifference(run, reference);
      EXPECT_LT(error, delay > 0 ? 0.2 : 0.01) << "delay " << delay;
      EXPECT_LT(run.stats.realizations, reference.stats.realizations);
      if (delay > 0) {
        p.integrator.accuracy = 1e-6;
        const KistemakerRun tighter =
            runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, p, {});
        ASSERT_FALSE(tighter.stats.failed) << tighter.stats.failure;
        EXPECT_LT(largestAngleDifference(tighter, reference), 0.5 * error);
      }
    }
  }
}

// Every integrator stops at the schedule's switches and restarts there (none
// steps past a switch and interpolates back): CPodes, a multistep method,
// agrees with the tight reference across both switches of the protocol to
// its accuracy. (Before it was told not to interpolate, its advanced state
// ran past the switch at 1.5 s and the angle was 0.5 to 9 deg off.)
TEST(IntegratorAccuracy, CPodesRestartsExactlyAtTheSwitches) {
  const Fixture f;
  const KistemakerProtocol tight = tightReference(f.protocol);
  KistemakerProtocol cpodes = f.protocol;
  cpodes.integrator.kind = IntegratorKind::kCPodes;
  cpodes.integrator.accuracy = 1e-5;
  const KistemakerRun reference =
      runKistemaker(f.model, f.eps, ControllerType::kAlpha, tight, {});
  const KistemakerRun run =
      runKistemaker(f.model, f.eps, ControllerType::kAlpha, cpodes, {});
  ASSERT_FALSE(run.stats.failed) << run.stats.failure;
  ASSERT_EQ(run.angle_deg.t.size(), reference.angle_deg.t.size());
  double worst = 0;
  for (std::size_t i = 0; i < run.angle_deg.t.size(); ++i) {
    worst =
        std::max(worst, std::fabs(run.angle_deg.value[i] - reference.angle_deg.value[i]));
  }
  EXPECT_LT(worst, 0.01);
}

// Outputs are interpolated between steps and never end one: a coarser
// output interval gives bit-identical values at the shared times.
TEST(IntegratorAccuracy, OutputIntervalDoesNotChangeTheTrajectory) {
  const Fixture f;
  KistemakerProtocol coarse = f.protocol;
  coarse.dt_out_s = 0.01;
  const KistemakerRun fine =
      runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, f.protocol, {});
  const KistemakerRun sparse =
      runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, coarse, {});
  ASSERT_EQ(sparse.angle_deg.t.size(), 301u);
  EXPECT_EQ(fine.stats.steps, sparse.stats.steps);
  for (std::size_t k = 0; k < sparse.angle_deg.t.size(); ++k) {
    EXPECT_EQ(sparse.angle_deg.value[k], fine.angle_deg.value[10 * k])
        << "t " << sparse.angle_deg.t[k];
  }
}

}  // namespace
}  // namespace ehtm
