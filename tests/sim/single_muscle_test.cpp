#include "sim/single_muscle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "muscle/activation_dynamics.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/isometric_force_length.h"

namespace ehtm {
namespace {

MuscleParameters bicepsLongHead(ActivationModel model) {
  MuscleParameters p = withTable1Defaults(283.0, 0.10918, 0.19362);
  p.activation.model = model;
  return p;
}

std::vector<SingleMuscleRow> run(const MuscleParameters& p,
                                 const SingleMuscleProtocol& protocol,
                                 SimulationStats* stats = nullptr) {
  std::vector<SingleMuscleRow> rows;
  const SimulationStats s =
      runSingleMuscle(p, protocol, [&](const SingleMuscleRow& r) { rows.push_back(r); });
  EXPECT_FALSE(s.failed) << s.failure;
  if (stats != nullptr) *stats = s;
  return rows;
}

TEST(SingleMuscle, IsometricContractionRisesToFmaxTimesFisomAndFallsBack) {
  const MuscleParameters p = bicepsLongHead(ActivationModel::kZajac);
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::constant(0.31);
  protocol.controller.stim_open =
      PiecewiseLinear::parse("0:0,0.1:0,0.1:1,1.1:1,1.1:0", "stim");
  protocol.duration_s = 2.0;
  const auto rows = run(p, protocol);
  ASSERT_EQ(rows.size(), 2001u);
  // Row 0: the initial equilibrium.
  EXPECT_DOUBLE_EQ(rows[0].t, 0.0);
  EXPECT_NEAR(rows[0].v_CE, 0.0, 1e-12);
  EXPECT_NEAR(rows[0].q, p.activation.q0, 1e-15);
  // Plateau at t = 1.1 s: F_MTU = F_max q F_isom(l_CE) + F_PEE, q = 1.
  const SingleMuscleRow& plateau = rows[1100];
  EXPECT_NEAR(plateau.t, 1.1, 1e-12);
  EXPECT_NEAR(plateau.q, 1.0, 1e-12);
  const double expected = p.F_max * isometricForceLength(p, plateau.l_CE) + plateau.F_PEE;
  EXPECT_NEAR(plateau.F_MTU, expected, 1e-4 * p.F_max);
  // Force rises monotonically, up to integration noise: at accuracy 1e-5 the
  // scaled fibre length is controlled to ~1e-6 m, which the tendon's linear
  // stiffness (~3.4e4 N/m) turns into ~0.03 N = 1e-4 F_max.
  for (int i = 101; i < 1100; ++i) {
    ASSERT_GE(rows[i].F_MTU, rows[i - 1].F_MTU - 1e-4 * p.F_max) << "t " << rows[i].t;
  }
  // And falls back near the resting force after the stimulation stops.
  EXPECT_NEAR(rows.back().F_MTU, rows[0].F_MTU, 0.01 * p.F_max);
  EXPECT_LT(rows.back().q, 0.01);
}

// The Simbody layer against an independent fine RK4 integration of the same
// equations (lib/muscle only), for a length ramp and a stimulation ramp.
TEST(SingleMuscle, MatchesIndependentFixedStepIntegration) {
  for (ActivationModel model : {ActivationModel::kZajac, ActivationModel::kHatze,
                                ActivationModel::kHatzeSimplified}) {
    const MuscleParameters p = bicepsLongHead(model);
    const MuscleModel m(p);
    SingleMuscleProtocol protocol;
    protocol.l_MTU_m = PiecewiseLinear::parse("0:0.30,0.2:0.30,0.4:0.32,0.6:0.29", "l");
    protocol.controller.stim_open =
        PiecewiseLinear::parse("0:0,0.05:0,0.25:0.8,0.5:0.3", "stim");
    protocol.duration_s = 0.8;
    protocol.dt_out_s = 0.01;
    protocol.integrator.accuracy = 1e-9;
    const auto rows = run(p, protocol);

    // Reference: RK4 at 10 us on the pure functions; the curves are evaluated
    // on the piece in force at the step start, as the Simbody run does.
    const auto& a = p.activation;
    double l_CE = solveFibreEquilibrium(m, 0.30, restingActivationState(a)).l_CE;
    double act = restingActivationState(a);
    const double h = 1e-5;
    const auto derivs = [&](double t_piece, double t, double l, double x, double* dl,
                            double* dx) {
      const double q = activity(a, x, l / p.l_CEopt);
      const ContractionResult r =
          contractionDynamics(m, {l, protocol.l_MTU_m.valueOnPiece(t_piece, t),
                                  protocol.l_MTU_m.slopeOnPiece(t_piece, t), q});
      *dl = r.v_CE;
      *dx = activationStateDerivative(
          a, x, protocol.controller.stim_open.valueOnPiece(t_piece, t));
    };
    for (int i = 0; i < 80000; ++i) {
      const double t = i * h, tp = t + 1e-12;
      double k1l, k1x, k2l, k2x, k3l, k3x, k4l, k4x;
      derivs(tp, t, l_CE, act, &k1l, &k1x);
      derivs(tp, t + h / 2, l_CE + h / 2 * k1l, act + h / 2 * k1x, &k2l, &k2x);
      derivs(tp, t + h / 2, l_CE + h / 2 * k2l, act + h / 2 * k2x, &k3l, &k3x);
      derivs(tp, t + h, l_CE + h * k3l, act + h * k3x, &k4l, &k4x);
      l_CE += h / 6 * (k1l + 2 * k2l + 2 * k3l + k4l);
      act += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      if ((i + 1) % 1000 == 0) {
        const SingleMuscleRow& r = rows[(i + 1) / 1000];
        ASSERT_NEAR(r.l_CE, l_CE, 1e-7) << activationModelName(model) << " t " << r.t;
      }
    }
  }
}

TEST(SingleMuscle, SameInputsGiveBitIdenticalRows) {
  const MuscleParameters p = bicepsLongHead(ActivationModel::kHatzeSimplified);
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::parse("0:0.30,0.5:0.33", "l");
  protocol.controller.stim_open = PiecewiseLinear::parse("0:0.2,0.3:1", "stim");
  protocol.duration_s = 0.6;
  const auto a = run(p, protocol);
  const auto b = run(p, protocol);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].F_MTU, b[i].F_MTU);
    EXPECT_EQ(a[i].l_CE, b[i].l_CE);
  }
}

TEST(SingleMuscle, SlackMtuAtStartIsAnError) {
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::constant(0.15);  // below l_SEE0 = 0.19362 m
  EXPECT_THROW(runSingleMuscle(bicepsLongHead(ActivationModel::kZajac), protocol,
                               [](const SingleMuscleRow&) {}),
               std::runtime_error);
}

}  // namespace
}  // namespace ehtm

namespace ehtm {
namespace {

// Any controller on one MTU (as umat41's own examples run it): a delayed
// lambda controller reads the fibre length one delay ago, its term is Eq. 4
// on what it read, and the CSV's columns show both.
TEST(SingleMuscle, ADelayedLambdaControllerReadsTheFibreOneDelayAgo) {
  const MuscleParameters p = withTable1Defaults(283.0, 0.10918, 0.19362);
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::parse("0:0.31,0.2:0.31,0.6:0.33", "l_MTU");
  protocol.duration_s = 0.6;
  protocol.controller.type = ControllerType::kLambda;
  protocol.controller.lambda_m = PiecewiseLinear::constant(0.105);
  protocol.controller.delay_s = 0.02;
  std::vector<SingleMuscleRow> rows;
  const SimulationStats stats =
      runSingleMuscle(p, protocol, [&](const SingleMuscleRow& r) { rows.push_back(r); });
  ASSERT_FALSE(stats.failed) << stats.failure;
  ASSERT_EQ(rows.size(), 601u);
  double largest_feedback = 0;
  for (std::size_t k = 30; k < rows.size(); ++k) {
    const SingleMuscleRow& r = rows[k];
    // The output grid is 1 ms: the row 20 before is t - delay.
    const SingleMuscleRow& then = rows[k - 20];
    EXPECT_NEAR(r.l_CE_delayed, then.l_CE, 1e-6) << r.t;
    // The delayed speed is the slope of the cubic Hermite over steps up to one
    // delay long (error O(h^3), delay_line.h): within 2 mm/s here, the most
    // next to the ramp's kinks, where v_CE turns fastest.
    EXPECT_NEAR(r.v_CE_delayed, then.v_CE, 2e-3) << r.t;
    const double L = (3.0 * (r.l_CE_delayed - 0.105) + 1.0 * r.v_CE_delayed) / p.l_CEopt;
    EXPECT_NEAR(r.stim_feedback, L, 1e-12) << r.t;
    EXPECT_NEAR(r.stim, clamp01(L), 1e-12) << r.t;
    largest_feedback = std::max(largest_feedback, r.stim_feedback);
  }
  EXPECT_GT(largest_feedback, 0.1);  // stretched beyond lambda: the controller acts

  protocol.controller.history_start = HistoryStart::kZero;
  rows.clear();
  runSingleMuscle(p, protocol, [&](const SingleMuscleRow& r) { rows.push_back(r); });
  for (const SingleMuscleRow& r : rows) {
    if (r.t < 0.02 - 1e-12) {
      EXPECT_EQ(r.stim_feedback, 0.0) << r.t;
    }
  }
  EXPECT_NE(rows[25].stim_feedback, 0.0);
}

}  // namespace
}  // namespace ehtm

namespace ehtm {
namespace {

// Golgi feedback on an isometric MTU: the run settles where STIM = 0.6 +
// G (F_SEE / F_max - F_ref) and F_SEE is the fibre's static equilibrium force
// at the activation that STIM holds (a fixed point the simulation must find);
// the term read the tendon force one delay ago.
TEST(SingleMuscle, GolgiFeedbackSettlesAtItsFixedPointAndReadsTheDelayedForce) {
  const MuscleParameters p = bicepsLongHead(ActivationModel::kZajac);
  const double l_MTU = 0.31;
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::constant(l_MTU);
  protocol.controller.stim_open = PiecewiseLinear::parse("0:0,0.1:0,0.1:0.6", "stim");
  protocol.controller.golgi_gain = -0.8;  // autogenic inhibition
  protocol.controller.golgi_delay_s = 0.02;
  protocol.controller.golgi_reference = 0.1;
  protocol.duration_s = 2.0;
  const auto rows = run(p, protocol);
  ASSERT_EQ(rows.size(), 2001u);
  const SingleMuscleRow& end = rows.back();
  EXPECT_NEAR(end.stim, 0.6 - 0.8 * (end.F_SEE / p.F_max - 0.1), 1e-6);
  const MuscleModel muscle(p);
  const FibreEquilibrium eq =
      solveFibreEquilibrium(muscle, l_MTU, steadyActivationState(p.activation, end.stim));
  const double F_static = contractionDynamics(muscle, {eq.l_CE, l_MTU, 0.0, eq.q}).F_SEE;
  EXPECT_NEAR(end.F_SEE, F_static, 1e-4 * p.F_max);
  // Inhibition lowers the force measurably against the same STIM without it.
  SingleMuscleProtocol plain = protocol;
  plain.controller.golgi_gain = 0.0;
  EXPECT_LT(end.F_SEE, 0.9 * run(p, plain).back().F_SEE);
  for (std::size_t k = 40; k < rows.size(); ++k) {
    // 1 ms rows: 20 rows before is t - delay (cubic Hermite with the SEE's exact
    // slope: 0.012 N at most here; linear interpolation was off by 1.3 N).
    EXPECT_NEAR(rows[k].F_SEE_delayed, rows[k - 20].F_SEE, 1e-4 * p.F_max) << rows[k].t;
    EXPECT_NEAR(rows[k].stim_golgi, -0.8 * (rows[k].F_SEE_delayed / p.F_max - 0.1),
                1e-12);
  }
}

}  // namespace
}  // namespace ehtm
