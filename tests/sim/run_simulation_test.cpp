// lib/sim alone, on one-body systems with known solutions: the schedule clock,
// the run loop (steps end at breakpoints, outputs interpolated exactly where
// the solution is a cubic, the failure path keeps its rows, other exceptions
// propagate), a muscle force on a sliding body, and the delay line's step
// limit wherever a delayed controller is added.

#include "sim/run_simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/input_error.h"
#include "common/piecewise_linear.h"
#include "sim/muscle_force.h"
#include "sim/prescribed_length_path.h"
#include "sim/schedule_clock.h"

namespace ehtm {
namespace {

// A torque on the body's one mobility, from a schedule on the clock.
class ScheduledTorque : public SimTK::Force::Custom::Implementation {
 public:
  ScheduledTorque(const SimTK::MobilizedBody& body, PiecewiseLinear torque,
                  const ScheduleClock& clock, double nan_after_s)
      : body_(body),
        torque_(std::move(torque)),
        clock_(clock),
        nan_after_s_(nan_after_s) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility) const override {
    double tau = torque_.valueOnPiece(clock_.activeTime(s), s.getTime());
    if (s.getTime() > nan_after_s_) tau = NAN;  // a model that breaks down
    body_.applyOneMobilityForce(s, 0, tau, mobility);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& body_;
  PiecewiseLinear torque_;
  const ScheduleClock& clock_;
  double nan_after_s_;
};

// A body on a pin with moment of inertia I about the axis, driven by a
// scheduled torque: u(t) is the torque's integral over I, q its double integral.
struct PinUnderTorque {
  static constexpr double kInertia = 0.05;  // kg m^2 about z
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  ScheduleClock clock{forces};
  SimTK::MobilizedBody::Pin body{
      matter.Ground(), SimTK::Transform(),
      SimTK::Body::Rigid(
          SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1, 1, kInertia))),
      SimTK::Transform()};
  SimTK::State state;

  /// With a spring (stiffness > 0 [N m/rad], about q = 0) q'' = -(k/I) q
  /// adds to the torque: q = q0 cos(w t) is no polynomial.
  explicit PinUnderTorque(const PiecewiseLinear& torque,
                          double nan_after_s = SimTK::Infinity,
                          double spring_N_m_per_rad = 0.0) {
    clock.addBreakpoints(torque.breakpoints());
    SimTK::Force::Custom(forces, new ScheduledTorque(body, torque, clock, nan_after_s));
    if (spring_N_m_per_rad > 0)
      SimTK::Force::MobilityLinearSpring(forces, body, SimTK::MobilizerQIndex(0),
                                         spring_N_m_per_rad, 0.0);
    state = system.realizeTopology();
    system.realize(state, SimTK::Stage::Position);
  }
  SimulationStats run(double end_s, double dt_out_s, const OutputCallback& out,
                      IntegratorSettings settings = {}) {
    return runSimulation(system, state, clock, settings, end_s, dt_out_s, out);
  }
};

TEST(ScheduleClock, BreakpointsAreSortedOnceAndTheSmallestStepLimitWins) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  ScheduleClock clock(forces);
  clock.addBreakpoints({0.5, 0.1, 0.5});
  clock.addBreakpoints({0.3});
  EXPECT_EQ(clock.maxStep(), 0.0);
  clock.limitStep(0.02);
  clock.limitStep(0.05);
  EXPECT_EQ(clock.maxStep(), 0.02);
  EXPECT_THROW(clock.limitStep(0.0), std::logic_error);
  SimTK::State s = system.realizeTopology();
  EXPECT_EQ(clock.nextBreakpoint(0.0, false), 0.1);
  EXPECT_EQ(clock.nextBreakpoint(0.1, false), 0.3);
  EXPECT_EQ(clock.nextBreakpoint(0.1, true), 0.1);
  EXPECT_EQ(clock.nextBreakpoint(0.5, false), SimTK::Infinity);
  clock.setActiveTime(s, 0.3);
  EXPECT_EQ(clock.activeTime(s), 0.3);
  EXPECT_THROW(clock.addBreakpoints({0.7}), std::logic_error);
}

// Simbody's default integrator and the project's Rosenbrock-W and
// Dormand-Prince methods (over the realizations: this system has no direct
// right-hand side).
IntegratorSettings withKind(IntegratorKind kind) {
  IntegratorSettings s;
  s.kind = kind;
  return s;
}
const IntegratorKind kKinds[] = {IntegratorKind::kRungeKuttaMerson,
                                 IntegratorKind::kRosenbrockW,
                                 IntegratorKind::kDormandPrince};

TEST(RunSimulation, StepsEndAtBreakpointsSoAStepInTheTorqueIsIntegratedExactly) {
  for (IntegratorKind kind : kKinds) {
    SCOPED_TRACE(integratorName(kind));
    // tau = 1 N m until 0.3 s, then -2 N m: u is piecewise linear, q piecewise
    // quadratic. An error-controlled step across the switch would smear it.
    PinUnderTorque pin(PiecewiseLinear::parse("0:1,0.3:1,0.3:-2", "torque"));
    std::vector<double> t, q, u;
    const SimulationStats stats = pin.run(
        0.5, 0.01,
        [&](const SimTK::State& s) {
          t.push_back(s.getTime());
          q.push_back(pin.body.getOneQ(s, 0));
          u.push_back(pin.body.getOneU(s, 0));
        },
        withKind(kind));
    ASSERT_FALSE(stats.failed) << stats.failure;
    ASSERT_EQ(t.size(), 51u);
    const double I = PinUnderTorque::kInertia;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double tk = t[k];
      const double u_exact = tk <= 0.3 ? tk / I : (0.3 - 2 * (tk - 0.3)) / I;
      const double q_exact =
          tk <= 0.3 ? tk * tk / (2 * I)
                    : (0.09 / 2 + 0.3 * (tk - 0.3) - (tk - 0.3) * (tk - 0.3)) / I;
      EXPECT_NEAR(u[k], u_exact, 1e-10) << "t " << tk;
      // Outputs between steps are cubic Hermite interpolants: exact for a quadratic.
      EXPECT_NEAR(q[k], q_exact, 1e-10) << "t " << tk;
    }
    EXPECT_NEAR(t[30], 0.3, 1e-15);  // the row at the switch shows the state after it
  }
}

// On a pin with a spring (q = cos(w t)), outputs read from the state vector
// (RunHooks::state_output) are the
// realized outputs' values bit for bit, at the steps' ends and between them;
// between steps they follow the exact solution to the cubic Hermite
// interpolant's order: with fixed steps halved, the largest error of the
// outputs between steps falls by about 2^4.
TEST(RunSimulation, StateOutputsEqualRealizedOnesAndConvergeAtTheInterpolantsOrder) {
  double previous = 0;
  for (double h : {0.02, 0.01, 0.005}) {
    const double k = 4.0;  // N m / rad
    PinUnderTorque pin(PiecewiseLinear::constant(0.0), SimTK::Infinity, k);
    pin.body.setOneQ(pin.state, 0, 1.0);
    const auto exact = [&](double t) {
      return std::cos(std::sqrt(k / PinUnderTorque::kInertia) * t);
    };
    IntegratorSettings fixed;
    fixed.fixed_step_s = h;
    std::vector<double> realized, from_y;
    const SimulationStats a = runSimulation(
        pin.system, pin.state, pin.clock, fixed, 1.0, 0.001,
        [&](const SimTK::State& s) { realized.push_back(pin.body.getOneQ(s, 0)); });
    RunHooks hooks;
    hooks.state_output_indices = {pin.state.getQStart()};
    hooks.state_output = [&](double, const std::vector<double>& q) {
      ASSERT_EQ(q.size(), 1u);
      from_y.push_back(q[0]);
    };
    runSimulation(
        pin.system, pin.state, pin.clock, fixed, 1.0, 0.001, [](const SimTK::State&) {},
        hooks);
    ASSERT_FALSE(a.failed) << a.failure;
    ASSERT_EQ(realized.size(), 1001u);
    ASSERT_EQ(from_y, realized);
    double worst = 0;
    for (std::size_t i = 0; i < realized.size(); ++i)
      worst = std::max(worst, std::fabs(realized[i] - exact(0.001 * i)));
    if (previous > 0) {
      EXPECT_GT(previous / worst, 10.0) << "h " << h;
      EXPECT_LT(previous / worst, 24.0) << "h " << h;
    }
    previous = worst;
  }
}

TEST(RunSimulation, AFailureEndsTheRunWithWhenAndWhyAndKeepsTheRows) {
  for (IntegratorKind kind : kKinds) {
    SCOPED_TRACE(integratorName(kind));
    PinUnderTorque pin(PiecewiseLinear::constant(1.0), 0.2);
    std::vector<double> t;
    const SimulationStats stats = pin.run(
        0.5, 0.01,
        [&](const SimTK::State& s) {
          t.push_back(s.getTime());
          EXPECT_TRUE(std::isfinite(pin.body.getOneQ(s, 0)));  // no NaN reaches an output
        },
        withKind(kind));
    EXPECT_TRUE(stats.failed);
    EXPECT_NE(stats.failure.find("simulation failed at t = "), std::string::npos)
        << stats.failure;
    EXPECT_NE(stats.failure.find("no longer finite"), std::string::npos) << stats.failure;
    // The rows up to the last finite step stand; none comes from beyond it.
    ASSERT_FALSE(t.empty());
    EXPECT_LE(t.back(), 0.2);
    EXPECT_LT(t.back(), stats.simulated_time_s);
    EXPECT_LT(stats.simulated_time_s, 0.5);
  }
}

TEST(RunSimulation, AnExceptionOfTheOutputCallbackPropagatesAndIsNoFailedSimulation) {
  PinUnderTorque pin(PiecewiseLinear::constant(1.0));
  int rows = 0;
  EXPECT_THROW(pin.run(0.5, 0.01,
                       [&](const SimTK::State&) {
                         if (++rows == 5) throw std::logic_error("a bug in the callback");
                       }),
               std::logic_error);
  EXPECT_EQ(rows, 5);
}

// A muscle along a slider: l_MTU = offset - x, so its tension pulls the body
// towards -x... here towards the origin of the path, at x decreasing length.
class SliderPath : public MusclePath {
 public:
  SliderPath(const SimTK::MobilizedBody& body, double offset_m)
      : body_(body), offset_m_(offset_m) {}
  PathGeometry geometry(const SimTK::State& s) const override {
    PathGeometry g;
    g.length = offset_m_ + body_.getOneQ(s, 0);
    // The tension pulls the body back along -x: force per unit tension (-1, 0, 0).
    g.addForce(body_.getMobilizedBodyIndex(), SimTK::Vec3(0), SimTK::Vec3(-1, 0, 0));
    return g;
  }
  double speed(const SimTK::State& s, const PathGeometry&) const override {
    return body_.getOneU(s, 0);
  }

 private:
  const SimTK::MobilizedBody& body_;
  double offset_m_;
};

TEST(MuscleForce, PullsAOneBodySystemWithItsMtuForce) {
  constexpr double kMass = 100.0;  // heavy: the fibre's own dynamics set the force
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  ScheduleClock clock(forces);
  const SimTK::MobilizedBody::Slider body(
      matter.Ground(), SimTK::Transform(),
      SimTK::Body::Rigid(SimTK::MassProperties(kMass, SimTK::Vec3(0), SimTK::Inertia(1))),
      SimTK::Transform());
  ControllerParameters alpha;
  alpha.stim_open = PiecewiseLinear::constant(0.5);
  const MuscleForce& muscle = MuscleForce::add(
      forces, "slider muscle", MuscleModel(withTable1Defaults(283.0, 0.10918, 0.19362)),
      std::make_unique<SliderPath>(body, 0.31), alpha, clock);
  SimTK::State s = system.realizeTopology();
  system.realize(s, SimTK::Stage::Position);
  muscle.equilibrateFibre(s);
  int checked = 0;
  double largest = 0;
  const SimulationStats stats = runSimulation(
      system, s, clock, IntegratorSettings{}, 0.3, 0.02, [&](const SimTK::State& out) {
        system.realize(out, SimTK::Stage::Acceleration);
        const double F = muscle.outputs(out).forces.F_MTU;
        largest = std::max(largest, F);
        // Newton: the body's acceleration is the muscle's pull over its mass.
        EXPECT_NEAR(body.getOneUDot(out, 0), -F / kMass, 1e-12 * (1 + std::fabs(F)))
            << out.getTime();
        ++checked;
      });
  ASSERT_FALSE(stats.failed) << stats.failure;
  EXPECT_EQ(checked, 16);
  EXPECT_GT(largest, 50.0);  // the activated muscle pulls for real
}

TEST(MuscleForce, ADelayedControllerLimitsTheStepOfAnyRunToItsDelay) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  ScheduleClock clock(forces);
  ControllerParameters lambda;
  lambda.type = ControllerType::kLambda;
  lambda.lambda_m = PiecewiseLinear::constant(0.1);
  lambda.delay_s = 0.02;
  const MuscleForce& muscle = MuscleForce::add(
      forces, "delayed", MuscleModel(withTable1Defaults(283.0, 0.10918, 0.19362)),
      std::make_unique<PrescribedLengthPath>(PiecewiseLinear::constant(0.31), clock),
      lambda, clock);
  EXPECT_EQ(clock.maxStep(), kMaxStepPerDelay * 0.02);
  SimTK::State s = system.realizeTopology();
  system.realize(s, SimTK::Stage::Position);
  muscle.equilibrateFibre(s);
  const SimulationStats stats = runSimulation(system, s, clock, IntegratorSettings{}, 1.0,
                                              0.1, [](const SimTK::State&) {});
  ASSERT_FALSE(stats.failed) << stats.failure;
  // An isometric hold would take a handful of steps; the delay line forces 1/delay.
  EXPECT_GE(stats.steps, 50);
}

TEST(MuscleForce, ASlackMtuAtTheStartIsAnInputErrorNamingTheMuscle) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  ScheduleClock clock(forces);
  const MuscleForce& muscle = MuscleForce::add(
      forces, "BRAC", MuscleModel(withTable1Defaults(283.0, 0.10918, 0.19362)),
      std::make_unique<PrescribedLengthPath>(PiecewiseLinear::constant(0.1), clock),
      ControllerParameters{}, clock);
  SimTK::State s = system.realizeTopology();
  system.realize(s, SimTK::Stage::Position);
  try {
    muscle.equilibrateFibre(s);
    FAIL() << "a slack MTU started";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("muscle BRAC"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ehtm
