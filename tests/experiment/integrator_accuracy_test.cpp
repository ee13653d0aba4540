// The default integrator settings against a tight reference on the
// Kistemaker protocol, and the output interval's independence.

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

// Documented in docs/performance.md: the default (rk_merson, accuracy 1e-5) keeps the
// elbow angle within 0.01 deg of a run at accuracy 1e-9 over the protocol.
TEST(IntegratorAccuracy, DefaultSettingsStayWithinTheDocumentedErrorOfATightRun) {
  const Fixture f;
  KistemakerProtocol tight = f.protocol;
  tight.integrator.accuracy = 1e-9;
  for (ControllerType type :
       {ControllerType::kAlpha, ControllerType::kHybridKistemaker}) {
    const KistemakerRun normal = runKistemaker(f.model, f.eps, type, f.protocol, {});
    const KistemakerRun reference = runKistemaker(f.model, f.eps, type, tight, {});
    ASSERT_EQ(normal.angle_deg.t.size(), reference.angle_deg.t.size());
    double worst = 0;
    for (std::size_t i = 0; i < normal.angle_deg.t.size(); ++i) {
      worst = std::max(
          worst, std::fabs(normal.angle_deg.value[i] - reference.angle_deg.value[i]));
    }
    EXPECT_LT(worst, 0.01) << controllerTypeName(type);
    EXPECT_LT(normal.stats.realizations, reference.stats.realizations);
  }
}

double largestAngleDifference(const KistemakerRun& a, const KistemakerRun& b) {
  EXPECT_EQ(a.angle_deg.t.size(), b.angle_deg.t.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.angle_deg.t.size() && i < b.angle_deg.t.size(); ++i)
    worst = std::max(worst, std::fabs(a.angle_deg.value[i] - b.angle_deg.value[i]));
  return worst;
}

// The project's methods (rosenbrock_w over the realizations, dormand_prince
// over the arm's direct right-hand side) at the default accuracy against the
// rk_merson 1e-9 reference on the hybrid protocol, through both switches and
// the unlocking of the elbow: within 0.01 deg, as the default rk_merson.
// With a 25 ms delay (trial stages read only the accepted history) the
// delayed loop amplifies every method's local errors: docs/performance.md documents
// 0.05 deg for the explicit methods there, rk_merson's 0.014 included.
TEST(IntegratorAccuracy, TheProjectsMethodsStayWithinTheDocumentedErrorOfATightRun) {
  const Fixture f;
  for (double delay : {0.0, 0.025}) {
    KistemakerProtocol tight = f.protocol;
    tight.delay_s = delay;
    tight.integrator.accuracy = 1e-9;
    const KistemakerRun reference =
        runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, tight, {});
    for (IntegratorKind kind :
         {IntegratorKind::kRungeKuttaMerson, IntegratorKind::kRosenbrockW,
          IntegratorKind::kDormandPrince}) {
      SCOPED_TRACE(integratorName(kind));
      // (rk_merson without delay: DefaultSettingsStayWithinTheDocumentedError...)
      if (delay == 0 && kind == IntegratorKind::kRungeKuttaMerson) continue;
      KistemakerProtocol p = f.protocol;
      p.delay_s = delay;
      p.integrator.kind = kind;
      const KistemakerRun run =
          runKistemaker(f.model, f.eps, ControllerType::kHybridKistemaker, p, {});
      ASSERT_FALSE(run.stats.failed) << run.stats.failure;
      const bool delayed_explicit = delay > 0 && kind != IntegratorKind::kRosenbrockW;
      EXPECT_LT(largestAngleDifference(run, reference), delayed_explicit ? 0.05 : 0.01)
          << "delay " << delay;
      EXPECT_LT(run.stats.realizations, reference.stats.realizations);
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
  KistemakerProtocol tight = f.protocol, cpodes = f.protocol;
  tight.integrator.accuracy = 1e-9;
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
