// The controllers inside the muscles, on the nine-muscle arm.

#include <gtest/gtest.h>

#include "arm_fixtures.h"
#include "common/units.h"

#include <cmath>
#include <string>
#include <vector>

#include "arm/arm_protocol.h"
#include "arm/arm_system.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {
namespace {

struct Posture {
  ArmModel model;
  std::vector<double> stim;        // the hand-found co-contraction
  std::vector<double> l_CE_eq;     // fibre lengths it settles to at 90 deg
  std::vector<double> activation;  // steady activation states of that STIM
};

// The female arm held at 90 deg by the hand-found co-contraction (gravity
// off), and the fibre lengths it settles to: the lambda targets of this posture.
Posture ninetyDegrees() {
  Posture p;
  p.model = test::femaleArm();
  const ArmProtocol protocol = readArmProtocol(
      test::sourcePath("experiments/examples/cocontraction_hold_90deg_viva.json"),
      p.model);
  for (const ControllerParameters& c : protocol.setup.controllers)
    p.stim.push_back(c.stim_open.value(0));
  p.activation = initialActivationStates(p.model, protocol);
  ArmSetup setup = protocol.setup;
  setup.hold_until_s = 10.0;  // locked: the fibres settle at exactly 90 deg
  const ArmSystem arm(p.model, setup);
  SimTK::State end;
  arm.run(arm.initialState(90 * kRadPerDeg, p.activation), protocol.integrator, 1.0, 0.1,
          [&](const SimTK::State& s) { end = s; });
  arm.system().realize(end, SimTK::Stage::Dynamics);
  for (int i = 0; i < arm.muscleCount(); ++i)
    p.l_CE_eq.push_back(arm.muscle(i).outputs(end).l_CE);
  return p;
}

ArmSetup withControllers(const Posture& p, ControllerType type, double delay_s = 0.0) {
  ArmSetup setup;
  setup.gravity = false;
  for (std::size_t i = 0; i < p.model.muscles.size(); ++i) {
    ControllerParameters c;
    c.type = type;
    c.kp = 3.0;
    c.kd_s = 1.0;
    c.delay_s = delay_s;
    c.stim_open = PiecewiseLinear::constant(p.stim[i]);
    // Lambda alone: the target below the posture by the STIM it must give there.
    const double shift = type == ControllerType::kLambda
                             ? p.stim[i] * p.model.muscles[i].params.l_CEopt / c.kp
                             : 0.0;
    c.lambda_m = PiecewiseLinear::constant(p.l_CE_eq[i] - shift);
    setup.controllers.push_back(c);
  }
  return setup;
}

// Elbow displacement [deg] 1 s after a constant 1 N m flexing torque is applied at 0.5 s.
double displacementUnderTorque(const Posture& p, ArmSetup setup) {
  ExternalLoad load;
  load.kind = ExternalLoad::Kind::kElbowTorque;
  load.schedule = PiecewiseLinear::parse("0:0,0.5:0,0.5:1", "load");
  setup.loads = {load};
  const ArmSystem arm(p.model, setup);
  double before = 0, after = 0;
  IntegratorSettings integrator;
  const SimulationStats stats =
      arm.run(arm.initialState(90 * kRadPerDeg, p.activation), integrator, 1.5, 0.01,
              [&](const SimTK::State& s) {
                if (std::fabs(s.getTime() - 0.5) < 1e-9) before = arm.angle(s);
                after = arm.angle(s);
              });
  EXPECT_FALSE(stats.failed) << stats.failure;
  EXPECT_NEAR(before, 90 * kRadPerDeg,
              0.2 * kRadPerDeg);  // the posture holds before the load
  return (after - before) / kRadPerDeg;
}

TEST(ArmControllers, ClosedLoopIsStifferThanOpenLoop) {
  const Posture p = ninetyDegrees();
  const double alpha =
      displacementUnderTorque(p, withControllers(p, ControllerType::kAlpha));
  const double lambda =
      displacementUnderTorque(p, withControllers(p, ControllerType::kLambda));
  const double hybrid =
      displacementUnderTorque(p, withControllers(p, ControllerType::kHybridKistemaker));
  std::printf(
      "displacement under 1 N m: alpha %.3f deg, lambda %.3f deg, hybrid %.3f deg\n",
      alpha, lambda, hybrid);
  EXPECT_GT(alpha, 0.0);  // a flexing torque flexes
  EXPECT_LT(std::fabs(lambda), 0.5 * std::fabs(alpha));
  EXPECT_LT(std::fabs(hybrid), 0.5 * std::fabs(alpha));
}

TEST(ArmControllers, DelayedHybridOnAllNineMusclesIsFiniteAndBitIdenticalTwice) {
  const Posture p = ninetyDegrees();
  ArmSetup setup = withControllers(p, ControllerType::kHybridKistemaker, 0.025);
  // A switch of the equilibrium point at 1.5 s, as in the paper's protocol.
  for (auto& c : setup.controllers) {
    const double l = c.lambda_m.value(0);
    c.lambda_m = PiecewiseLinear({{0, l}, {1.5, l}, {1.5, 1.02 * l}}, "lambda");
  }
  std::vector<std::vector<double>> runs;
  for (int rep = 0; rep < 2; ++rep) {
    const ArmSystem arm(p.model, setup);
    std::vector<double> trace;
    const SimulationStats stats =
        arm.run(arm.initialState(90 * kRadPerDeg, p.activation), IntegratorSettings{},
                3.0, 0.001, [&](const SimTK::State& s) {
                  trace.push_back(arm.angle(s));
                  for (int i = 0; i < arm.muscleCount(); ++i) {
                    const MuscleOutputs& o = arm.muscle(i).outputs(s);
                    trace.push_back(o.stim.total);
                    trace.push_back(o.forces.F_MTU);
                  }
                });
    ASSERT_FALSE(stats.failed) << stats.failure;
    for (double v : trace) ASSERT_TRUE(std::isfinite(v));
    runs.push_back(trace);
  }
  ASSERT_EQ(runs[0].size(), 3001u * 19u);
  EXPECT_TRUE(runs[0] == runs[1]);  // bit for bit
}

// The step limit with delayed feedback is one delay (every trial stage reads
// the accepted history, interpolated by cubic Hermite). Limiting the step to
// an eighth of the delay, at a hundred times tighter accuracy, must give the
// same trajectory within the integrator's accuracy.
TEST(ArmControllers, DelayedFeedbackDoesNotDependOnTheStepLimit) {
  const Posture p = ninetyDegrees();
  ArmSetup setup = withControllers(p, ControllerType::kHybridStandard, 0.025);
  // At 0.2 s the flexors' targets shorten and the extensors' lengthen by 3 %.
  for (std::size_t i = 0; i < setup.controllers.size(); ++i) {
    ControllerParameters& c = setup.controllers[i];
    const double l = c.lambda_m.value(0);
    const double f = p.model.muscles[i].function == MuscleFunction::kFlexor ? 0.97 : 1.03;
    c.lambda_m = PiecewiseLinear({{0, l}, {0.2, l}, {0.2, f * l}}, "lambda");
  }
  const ArmSystem arm(p.model, setup);
  const auto trace = [&](const IntegratorSettings& settings, long* steps) {
    std::vector<double> angle;
    const SimulationStats stats = arm.run(
        arm.initialState(90 * kRadPerDeg, p.activation), settings, 1.2, 0.001,
        [&](const SimTK::State& s) { angle.push_back(arm.angle(s) / kRadPerDeg); });
    EXPECT_FALSE(stats.failed) << stats.failure;
    *steps = stats.steps;
    return angle;
  };
  long steps_default = 0, steps_fine = 0;
  const std::vector<double> coarse = trace(IntegratorSettings{}, &steps_default);
  IntegratorSettings fine;
  fine.accuracy = 1e-7;
  fine.max_step_s = 0.025 / 8;
  const std::vector<double> reference = trace(fine, &steps_fine);
  ASSERT_EQ(coarse.size(), reference.size());
  double worst = 0, moved = 0;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    worst = std::max(worst, std::fabs(coarse[i] - reference[i]));
    moved = std::max(moved, std::fabs(reference[i] - reference[0]));
  }
  std::printf(
      "delayed hybrid: largest angle difference %.2e deg (%ld against %ld steps), "
      "largest excursion %.2f deg\n",
      worst, steps_default, steps_fine, moved);
  EXPECT_GT(moved, 1.0);  // the shift moves the arm: the comparison means something
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(steps_default, steps_fine);
}

TEST(ArmControllers, ReflexFiresAfterStartPlusDelayAndActivationRisesSmoothly) {
  const ArmModel model = test::femaleArm();
  ArmSetup setup;
  for (const ArmMuscle& m : model.muscles) {
    ControllerParameters c;
    if (m.function == MuscleFunction::kFlexor) {
      c.type = ControllerType::kReflex;
      c.omega = 0.02;
      c.t_contr_s = 0.1;
      c.tau_s = 0.02;
    }
    setup.controllers.push_back(c);
  }
  const ArmSystem arm(model, setup);  // gravity on: the released forearm falls (extends)
  double first_fire = -1, largest_q_step = 0, longest_fibre_rel = 0;
  std::vector<double> q_prev(9, -1);
  const SimulationStats stats =
      arm.run(arm.initialState(100 * kRadPerDeg), IntegratorSettings{}, 0.6, 0.001,
              [&](const SimTK::State& s) {
                for (int i = 0; i < arm.muscleCount(); ++i) {
                  const MuscleOutputs& o = arm.muscle(i).outputs(s);
                  if (o.stim.reflex > 0 && first_fire < 0) first_fire = s.getTime();
                  if (q_prev[i] >= 0)
                    largest_q_step = std::max(largest_q_step, std::fabs(o.q - q_prev[i]));
                  q_prev[i] = o.q;
                  longest_fibre_rel = std::max(longest_fibre_rel,
                                               o.l_CE / model.muscles[i].params.l_CEopt);
                }
              });
  ASSERT_FALSE(stats.failed) << stats.failure;
  ASSERT_GT(first_fire, 0.0) << "the reflex never fired";
  EXPECT_GE(first_fire, 0.1 + 0.02 - 1e-12);
  // STIM jumps 0 -> 1 but q is continuous: with dgamma/dt = m (STIM - gamma)
  // <= m and dq/dgamma = (1 - q0) rho f(rho gamma), f(x) = 3x^2/(1 + x^3)^2 <=
  // f(2^(-1/3)) = 3 * 2^(-2/3) / 2.25, the activity moves at most
  // m rho_max f_max per second, rho_max = c eta (longest l_CE / l_CEopt).
  const ActivationParameters& a = model.muscles[0].params.activation;
  const double f_max = 3 * std::pow(2.0, -2.0 / 3.0) / 2.25;
  const double bound_per_ms = 1e-3 * a.m * a.c * a.eta * longest_fibre_rel * f_max;
  EXPECT_LT(largest_q_step, bound_per_ms);
  EXPECT_LT(bound_per_ms, 0.2);  // far from a jump of the stimulation's size (1)
  std::printf("reflex first fired at %.3f s; largest q step per ms %.4f (bound %.4f)\n",
              first_fire, largest_q_step, bound_per_ms);
}

}  // namespace
}  // namespace ehtm

namespace ehtm {
namespace {

// experiments/examples/golgi_hold_90deg_viva.json: the co-contraction hold
// with positive force feedback (gain 0.1, 20 ms, each reference the muscle's
// own tendon force at the hold). Before the load the term is ~0 (the arm
// stays at 90 deg); against the 1 N m flexing torque it stiffens the hold:
// the deflection at 2 s falls from 3.8 deg (gain 0) to 2.0 deg. Inhibitory
// feedback (autogenic inhibition, gain -0.2) unloads the muscles: 7.9 deg.
TEST(ArmControllers, GolgiFeedbackChangesTheDeflectionUnderALoad) {
  const ArmModel model = test::femaleArm();
  const ArmProtocol base = readArmProtocol(
      test::sourcePath("experiments/examples/golgi_hold_90deg_viva.json"), model);
  const auto deflection = [&](double gain, double* at_load) {
    ArmSetup setup = base.setup;
    for (ControllerParameters& c : setup.controllers) c.golgi_gain = gain;
    const ArmSystem arm(model, setup);
    double end = 0;
    const SimulationStats stats = arm.run(
        arm.initialState(base.start_angle_rad, initialActivationStates(model, base)),
        base.integrator, base.duration_s, 0.01, [&](const SimTK::State& s) {
          const double a = arm.angle(s) * kDegPerRad;
          if (std::fabs(s.getTime() - 1.0) < 1e-9) *at_load = a;
          end = a;
        });
    EXPECT_FALSE(stats.failed) << stats.failure;
    return end - 90.0;
  };
  double at_load_plain = 0, at_load_golgi = 0, at_load_inhibited = 0;
  const double plain = deflection(0.0, &at_load_plain);
  const double excited = deflection(0.1, &at_load_golgi);
  const double inhibited = deflection(-0.2, &at_load_inhibited);
  EXPECT_NEAR(at_load_golgi, 90.0, 0.01);  // the term is 0 at the hold
  EXPECT_NEAR(at_load_plain, 90.0, 0.01);
  EXPECT_GT(plain, 3.0);
  EXPECT_LT(excited, 0.6 * plain);
  EXPECT_GT(excited, 0.0);
  EXPECT_GT(inhibited, 1.5 * plain);
}

}  // namespace
}  // namespace ehtm
