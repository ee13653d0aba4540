// The arm's direct right-hand side (arm/arm_dynamics.h) against the Simbody
// system it stands in for: the same derivatives at any state (every
// controller type, delayed histories, both muscle types, all activation
// models, the joint stop, damping, loads, the support, the lock), the same
// path lengths and moment arms (and the moment arm is -dl/dq), the same
// inertia; and runs stepped with it give the same angles through either
// output path.

#include "arm/arm_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "arm/arm_system.h"
#include "arm_fixtures.h"
#include "common/units.h"

namespace ehtm {
namespace {

// The female arm with every variant the direct side must follow: passive
// damping, a three-element muscle, Zajac and constant activation, and one
// controller of each kind (with delays, a Golgi term and an external input).
ArmModel variedArm() {
  ArmModel m = test::femaleArm();
  m.elbow.damping_N_m_s_per_rad = 0.3;
  m.muscles[0].type = MuscleType::kHill3;
  m.muscles[1].params.activation.model = ActivationModel::kZajac;
  m.muscles[2].params.activation.model = ActivationModel::kConstant;
  m.muscles[2].params.activation.q = 0.2;
  m.muscles[3].params.activation.model = ActivationModel::kHatze;
  return m;
}

ArmSetup variedSetup(const ArmModel& m) {
  ArmSetup setup;
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    ControllerParameters c;
    c.stim_open = PiecewiseLinear::parse("0:0.1,0.05:0.3,0.2:0.2", "test");
    c.lambda_m = PiecewiseLinear::constant(0.95 * m.muscles[i].params.l_CEopt);
    setup.controllers.push_back(c);
  }
  std::vector<ControllerParameters>& c = setup.controllers;
  c[1].type = ControllerType::kLambda;
  c[1].delay_s = 0.02;
  c[2].type = ControllerType::kHybridKistemaker;
  c[2].delay_s = 0.025;
  c[3].type = ControllerType::kHybridStandard;
  c[4].type = ControllerType::kReflex;
  c[4].tau_s = 0.02;
  c[4].t_contr_s = 0.05;
  c[4].omega = 0.001;
  c[5].golgi_gain = -0.5;
  c[5].golgi_delay_s = 0.015;
  c[6].type = ControllerType::kHybridKistemaker;
  c[6].external = PiecewiseLinear::constant(0.1);
  c[6].kd_s = 0.5;
  c[7].type = ControllerType::kLambda;
  c[7].feedback_only_when_stretched = true;
  ExternalLoad torque;
  torque.schedule = PiecewiseLinear::parse("0:0,0.1:0.5", "test");
  ExternalLoad force;
  force.kind = ExternalLoad::Kind::kForearmForce;
  force.point_m = {0.25, 0.01, 0.0};
  force.direction = {0.0, -1.0, 0.0};
  force.schedule = PiecewiseLinear::constant(5.0);
  setup.loads = {torque, force};
  setup.support.enabled = true;
  setup.support.angle_rad = 50 * kRadPerDeg;
  setup.support.release_s = 0.3;
  return setup;
}

// A state after `t_s` of a run from 60 deg (histories filled), from the
// run's last output.
SimTK::State stateAfter(const ArmSystem& arm, double t_s) {
  IntegratorSettings integrator;
  SimTK::State last;
  const SimulationStats stats =
      arm.run(arm.initialState(60 * kRadPerDeg), integrator, t_s, t_s / 4,
              [&](const SimTK::State& s) { last = s; });
  EXPECT_FALSE(stats.failed) << stats.failure;
  return last;
}

std::vector<double> yOf(const SimTK::State& s) {
  std::vector<double> y(s.getNY());
  for (int i = 0; i < s.getNY(); ++i) y[i] = s.getY()[i];
  return y;
}

// Simbody's derivatives and the direct ones at the state, component by component.
void expectSameDerivatives(const ArmSystem& arm, const SimTK::State& s) {
  arm.system().realize(s, SimTK::Stage::Acceleration);
  const std::vector<double> y = yOf(s);
  std::vector<double> direct(y.size());
  arm.dynamics().derivatives(arm.stepContext(s), s.getTime(), y.data(), direct.data());
  for (int i = 0; i < s.getNY(); ++i) {
    const double simbody = s.getYDot()[i];
    EXPECT_NEAR(direct[i], simbody, 1e-10 * (1 + std::fabs(simbody)))
        << "y[" << i << "] at q = " << y[arm.dynamics().layout().q]
        << ", t = " << s.getTime();
  }
}

TEST(ArmDynamics, GivesTheSimbodySystemsDerivativesAtAnyState) {
  const ArmModel model = variedArm();
  const ArmSetup setup = variedSetup(model);
  const ArmSystem arm(model, setup);
  const SimTK::State base = stateAfter(arm, 0.12);
  for (int i = 0; i < arm.muscleCount(); ++i) {
    if (arm.muscle(i).keepsHistory()) {
      EXPECT_GT(arm.muscle(i).history(base).line.size(), 2u) << i;
    }
  }
  const ArmStateLayout& layout = arm.dynamics().layout();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // Angles across the range, below the support, and past both ends of the
  // joint's range (the stop acts there); speeds of both signs.
  for (double angle_deg : {-3.0, 30.0, 45.0, 60.0, 95.0, 120.0, 149.0, 152.0}) {
    SimTK::State s = base;
    s.setTime(base.getTime() +
              0.004 * (1 + unit(random)));  // within a step of the history
    s.updY()[layout.q] = angle_deg * kRadPerDeg;
    s.updY()[layout.u] = 3.0 * unit(random);
    for (int i = 0; i < arm.muscleCount(); ++i) {
      if (layout.fibre[i] >= 0) s.updY()[layout.fibre[i]] *= 1 + 0.02 * unit(random);
      if (layout.activation[i] >= 0)
        s.updY()[layout.activation[i]] = 0.3 + 0.2 * unit(random);
    }
    expectSameDerivatives(arm, s);
  }
}

TEST(ArmDynamics, HoldsAStillElbowWhileLockedAndFollowsTheJointLock) {
  const ArmModel model = variedArm();
  ArmSetup setup = variedSetup(model);
  setup.hold_until_s = 1.0;  // locked for the whole run
  setup.joint_lock.enabled = true;
  setup.joint_lock.angle_rad = 70 * kRadPerDeg;
  const ArmSystem locked(model, setup);
  const SimTK::State s = stateAfter(locked, 0.05);
  EXPECT_TRUE(locked.stepContext(s).locked);
  expectSameDerivatives(locked, s);
  std::vector<double> ydot(s.getNY());
  const std::vector<double> y = yOf(s);
  locked.dynamics().derivatives(locked.stepContext(s), s.getTime(), y.data(),
                                ydot.data());
  EXPECT_EQ(ydot[locked.dynamics().layout().q], 0.0);
  EXPECT_EQ(ydot[locked.dynamics().layout().u], 0.0);
  // Unlocked, the isometric lock's spring acts.
  setup.hold_until_s = 0.0;
  const ArmSystem spring(model, setup);
  SimTK::State free = stateAfter(spring, 0.05);
  free.updY()[spring.dynamics().layout().u] = 0.5;
  expectSameDerivatives(spring, free);
}

TEST(ArmDynamics, PathsAndInertiaAreTheSimbodySystemsAndTheMomentArmIsMinusDlDq) {
  const ArmModel model = test::femaleArm();
  const ArmSystem arm(model, ArmSystem::openLoop(std::vector<PiecewiseLinear>(
                                 model.muscles.size(), PiecewiseLinear::constant(0.0))));
  SimTK::State s = arm.system().getDefaultState();
  for (double angle_deg : {10.0, 45.0, 90.0, 120.0, 147.5}) {
    const double q = angle_deg * kRadPerDeg;
    arm.forearm().setOneQ(s, 0, q);
    arm.system().realize(s, SimTK::Stage::Position);
    for (int i = 0; i < arm.muscleCount(); ++i) {
      const PathKinematics k = arm.dynamics().kinematics().path(i, q);
      EXPECT_NEAR(k.length_m, arm.muscle(i).path().length(s), 1e-13) << i;
      EXPECT_NEAR(k.moment_arm_m, arm.momentArm(s, i), 1e-13) << i;
      const double h = 1e-6;
      const double dl_dq = (arm.dynamics().kinematics().path(i, q + h).length_m -
                            arm.dynamics().kinematics().path(i, q - h).length_m) /
                           (2 * h);
      EXPECT_NEAR(k.moment_arm_m, -dl_dq, 1e-8) << i << " at " << angle_deg << " deg";
    }
  }
  SimTK::Matrix M;
  arm.matter().calcM(s, M);
  EXPECT_NEAR(arm.dynamics().inertia(), M(0, 0), 1e-14);
}

// The direct side's all-paths evaluation shares the crossings that equal
// each other (the triceps' three heads over one cylinder), and gives each
// muscle's path bit for bit; a muscle whose crossing differs by a
// micrometre gets its own.
TEST(ArmDynamics, AllPathsAtOnceAreEachPathBitForBit) {
  for (ArmModel model : {test::femaleArm(), test::maleArm()}) {
    model.muscles[5].path.back().p_m[0] += 1e-6;  // TRLA's insertion apart
    const ElbowKinematics k(model);
    std::vector<PathKinematics> all(static_cast<std::size_t>(k.muscleCount()));
    for (int step = 0; step <= 300; ++step) {
      const Eigen::Matrix3d R = k.rotation(step * 0.5 * kRadPerDeg);
      k.paths(R, all.data());
      for (int i = 0; i < k.muscleCount(); ++i) {
        const PathKinematics one = k.path(i, R);
        EXPECT_EQ(all[static_cast<std::size_t>(i)].length_m, one.length_m) << i;
        EXPECT_EQ(all[static_cast<std::size_t>(i)].moment_arm_m, one.moment_arm_m) << i;
      }
    }
    // The moved insertion changed TRLA's crossing (so the loop above saw it
    // computed apart from TRLO's, not shared).
    const double q = 120 * kRadPerDeg;
    EXPECT_NE(k.path(5, q).length_m - k.route(5).constant_length_m,
              k.path(4, q).length_m - k.route(4).constant_length_m);
  }
}

TEST(ArmDynamics, ARunSteppedWithItGivesTheSameAnglesThroughEitherOutputPath) {
  // dormand_prince steps with the direct side; outputs realized for forces
  // (run) and outputs read from the state vector (runAngles) agree bit for bit.
  const ArmModel model = variedArm();
  const ArmSystem arm(model, variedSetup(model));
  IntegratorSettings dp;
  dp.kind = IntegratorKind::kDormandPrince;
  const SimTK::State s0 = arm.initialState(60 * kRadPerDeg);
  std::vector<double> realized, from_y;
  double torque_sum = 0;
  const SimulationStats a = arm.run(s0, dp, 0.4, 0.001, [&](const SimTK::State& s) {
    realized.push_back(arm.angle(s));
    torque_sum += arm.muscleTorque(s);
  });
  const SimulationStats b = arm.runAngles(
      s0, dp, 0.4, 0.001, [&](double, double angle, double) { from_y.push_back(angle); });
  ASSERT_FALSE(a.failed) << a.failure;
  ASSERT_FALSE(b.failed) << b.failure;
  EXPECT_EQ(realized, from_y);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_TRUE(std::isfinite(torque_sum));
  EXPECT_EQ(realized.size(), 401u);
}

}  // namespace
}  // namespace ehtm
