#include "arm/arm_system.h"

#include <gtest/gtest.h>

#include "arm_fixtures.h"
#include "common/units.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "arm/arm_protocol.h"
#include "arm/torque_angle.h"
#include "sim/single_muscle.h"

namespace ehtm {
namespace {

ArmSetup quiet(const ArmModel& model) {
  return ArmSystem::openLoop(
      std::vector<PiecewiseLinear>(model.muscles.size(), PiecewiseLinear::constant(0.0)));
}

TEST(ArmSystem, ForearmSwingingUnderGravityConservesEnergy) {
  ArmModel model = test::femaleArm();
  model.muscles.clear();
  model.elbow.range_min_rad = -170 * kRadPerDeg;  // keep the limits out of the swing
  model.elbow.range_max_rad = 170 * kRadPerDeg;
  const ArmSystem arm(model, quiet(model));
  const SimTK::State s0 = arm.initialState(60 * kRadPerDeg);
  arm.system().realize(s0, SimTK::Stage::Dynamics);
  const double e0 = arm.system().calcEnergy(s0);
  IntegratorSettings tight;
  tight.accuracy = 1e-9;
  double worst = 0.0, min_angle = 1e9;
  const SimulationStats stats = arm.run(s0, tight, 2.0, 0.01, [&](const SimTK::State& s) {
    worst = std::max(worst, std::fabs(arm.system().calcEnergy(s) - e0));
    min_angle = std::min(min_angle, arm.angle(s));
  });
  ASSERT_FALSE(stats.failed) << stats.failure;
  EXPECT_LT(min_angle, -50 * kRadPerDeg);  // it really swung through the hanging posture
  // Energy scale: m g r ~ 1.2 kg * 9.81 m/s^2 * 0.16 m ~ 1.9 J.
  EXPECT_LT(worst, 1e-6) << "energy drift " << worst << " J";
}

TEST(ArmSystem, MomentArmFromForcesMatchesPathLengthDerivative) {
  for (const ArmModel& model : {test::femaleArm(), test::maleArm()}) {
    const ArmSystem arm(model, quiet(model));
    SimTK::State s = arm.system().getDefaultState();
    for (double deg = 10; deg <= 145; deg += 15) {
      for (int i = 0; i < arm.muscleCount(); ++i) {
        const double h = 1e-6;
        const auto length = [&](double q) {
          arm.forearm().setOneQ(s, 0, q);
          arm.system().realize(s, SimTK::Stage::Position);
          return arm.muscle(i).path().length(s);
        };
        const double fd =
            -(length(deg * kRadPerDeg + h) - length(deg * kRadPerDeg - h)) / (2 * h);
        length(deg * kRadPerDeg);
        const double r = arm.momentArm(s, i);
        EXPECT_NEAR(r, fd, 1e-6 * std::fabs(fd) + 1e-12)
            << model.name << " " << model.muscles[i].id << " at " << deg << " deg";
      }
    }
  }
}

TEST(ArmSystem, MusclePowerEqualsMinusTorqueTimesSpeed) {
  const ArmModel model = test::femaleArm();
  const ArmProtocol protocol =
      readArmProtocol(test::sourcePath("experiments/examples/flexion_step.json"), model);
  const ArmSystem arm(model, protocol.setup);
  int checked = 0;
  const SimulationStats stats = arm.run(
      arm.initialState(protocol.start_angle_rad), protocol.integrator, 0.6, 0.01,
      [&](const SimTK::State& s) {
        double power = 0.0, scale = 0.0;
        for (int i = 0; i < arm.muscleCount(); ++i) {
          const MuscleOutputs& o = arm.muscle(i).outputs(s);
          power += o.forces.F_MTU * o.v_MTU;
          scale += std::fabs(o.forces.F_MTU * o.v_MTU);
        }
        const double joint_power = -arm.muscleTorque(s) * arm.angularSpeed(s);
        EXPECT_NEAR(power, joint_power, 1e-9 * scale + 1e-12) << "t " << s.getTime();
        ++checked;
      });
  ASSERT_FALSE(stats.failed) << stats.failure;
  EXPECT_EQ(checked, 61);
}

// The shared table (moment_arms.csv, cm, 50th-percentile male), scaled by the
// model's geometry scale. Muscles on fixed via points use the table's own via
// points, so its via-point columns must be matched to rounding (0.05 mm), and
// the full wrapping model within the via-point fit error (10.15 mm at worst,
// BRD at 0 deg; 10.2 mm with the table's rounding). The triceps wraps over the
// TRI cylinder as in the full model, so it must match the full model's
// columns: within 0.3 mm up to 145 deg (the difference is the wrap algorithm:
// a geodesic here, OpenSim's helix construction there). At 150 deg the full
// model flips sign (its cylinder takes the shorter way round past ~147 deg,
// an artefact the shared README describes); ours keeps the posterior side.
TEST(ArmSystem, MomentArmsMatchTheSharedGeometryTable) {
  std::ifstream in(test::sourcePath("models/reference/holzbaur2005_moment_arms.csv"));
  ASSERT_TRUE(in.good());
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> table;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    table.push_back(row);
  }
  ASSERT_EQ(table.size(), 31u);
  for (const auto& [model, scale] :
       {std::pair{test::maleArm(), 1.0}, std::pair{test::femaleArm(), 0.919538}}) {
    const ArmSystem arm(model, quiet(model));
    SimTK::State s = arm.system().getDefaultState();
    for (const auto& row : table) {
      const double deg = row[0];
      arm.forearm().setOneQ(s, 0, deg * kRadPerDeg);
      arm.system().realize(s, SimTK::Stage::Position);
      for (int i = 0; i < 9; ++i) {
        const ArmMuscle& m = model.muscles[i];
        const double ours_cm = 100 * arm.momentArm(s, i);
        const double full_cm = scale * row[1 + i];
        const double via_cm = scale * row[10 + i];
        if (deg >= 30) {
          EXPECT_EQ(ours_cm > 0, m.function == MuscleFunction::kFlexor)
              << m.id << " " << deg;
        }
        if (m.wrap_cylinder) {
          if (deg <= 145) {
            EXPECT_NEAR(ours_cm, full_cm, 0.03)
                << model.name << " " << m.id << " " << deg;
          }
          continue;
        }
        EXPECT_NEAR(ours_cm, via_cm, 0.005) << model.name << " " << m.id << " " << deg;
        if (deg <= 130) {
          EXPECT_NEAR(ours_cm, full_cm, 1.02 * scale) << m.id << " " << deg;
        }
      }
    }
  }
}

std::vector<std::pair<double, double>> runProtocol(const ArmModel& model,
                                                   const std::string& file,
                                                   SimulationStats* stats) {
  const ArmProtocol protocol =
      readArmProtocol(test::sourcePath("experiments/examples/") + file, model);
  const ArmSystem arm(model, protocol.setup);
  std::vector<std::pair<double, double>> angle_speed;
  *stats =
      arm.run(arm.initialState(protocol.start_angle_rad,
                               initialActivationStates(model, protocol)),
              protocol.integrator, protocol.duration_s, 0.01, [&](const SimTK::State& s) {
                angle_speed.emplace_back(arm.angle(s) / kRadPerDeg,
                                         arm.angularSpeed(s) / kRadPerDeg);
              });
  return angle_speed;
}

TEST(ArmSystem, RelaxedArmSettlesToAPassiveEquilibrium) {
  for (const ArmModel& model : {test::femaleArm(), test::maleArm()}) {
    SimulationStats stats;
    const auto a = runProtocol(model, "relaxed_3s.json", &stats);
    ASSERT_FALSE(stats.failed) << stats.failure;
    ASSERT_EQ(a.size(), 301u);
    for (const auto& [angle, speed] : a) {
      ASSERT_TRUE(std::isfinite(angle) && std::isfinite(speed));
      ASSERT_GT(angle, -1.0);
      ASSERT_LT(angle, 151.0);
    }
    EXPECT_LT(std::fabs(a.back().second), 1.0) << model.name;                // deg/s
    EXPECT_LT(std::fabs(a.back().first - a[250].first), 0.5) << model.name;  // last 0.5 s
  }
}

TEST(ArmSystem, HandFoundCocontractionHoldsTheElbowAtNinetyDegrees) {
  for (const auto& [model, file] :
       {std::pair{test::femaleArm(), "cocontraction_hold_90deg_viva.json"},
        std::pair{test::maleArm(), "cocontraction_hold_90deg_thums.json"}}) {
    SimulationStats stats;
    const auto a = runProtocol(model, file, &stats);
    ASSERT_FALSE(stats.failed) << stats.failure;
    for (const auto& [angle, speed] : a) EXPECT_NEAR(angle, 90.0, 0.5) << model.name;
    EXPECT_LT(std::fabs(a.back().second), 1.0);
  }
}

TEST(ArmSystem, TorqueAnglePeaks) {
  for (const ArmModel& model : {test::femaleArm(), test::maleArm()}) {
    const auto rows = torqueAngle(model, 0, 150, 5);
    double flex = 0, ext = 0, flex_at = 0, ext_at = 0;
    for (const auto& r : rows) {
      if (r.flexor_torque_N_m > flex) flex = r.flexor_torque_N_m, flex_at = r.angle_deg;
      if (r.extensor_torque_N_m > ext) ext = r.extensor_torque_N_m, ext_at = r.angle_deg;
    }
    EXPECT_GE(flex_at, 80) << model.name;
    EXPECT_LE(flex_at, 100) << model.name;
    EXPECT_GE(ext_at, 80) << model.name;
    EXPECT_LE(ext_at, 100) << model.name;
  }
}

// The same muscle, fibre and stimulation in the arm (elbow locked) and alone
// at the path length of that angle: the same numbers within the accuracy.
TEST(ArmSystem, LockedArmMuscleEqualsSingleMuscleAtThatLength) {
  const ArmModel model = test::femaleArm();
  ArmSetup setup = quiet(model);
  const PiecewiseLinear stim =
      PiecewiseLinear::parse("0:0,0.05:0,0.05:1,0.4:1,0.4:0", "stim");
  setup.controllers[0].stim_open = stim;  // BILH
  setup.hold_until_s = 10.0;              // locked throughout
  const ArmSystem arm(model, setup);
  const SimTK::State s0 = arm.initialState(80 * kRadPerDeg);
  const double l_MTU = arm.muscle(0).path().length(s0);
  IntegratorSettings tight;
  tight.accuracy = 1e-9;
  std::vector<double> arm_l_CE;
  ASSERT_FALSE(arm.run(s0, tight, 0.6, 0.01,
                       [&](const SimTK::State& s) {
                         EXPECT_NEAR(arm.angle(s), 80 * kRadPerDeg, 1e-12);
                         arm_l_CE.push_back(arm.muscle(0).outputs(s).l_CE);
                       })
                   .failed);
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::constant(l_MTU);
  protocol.controller.stim_open = stim;
  protocol.duration_s = 0.6;
  protocol.dt_out_s = 0.01;
  protocol.integrator = tight;
  std::size_t k = 0;
  runSingleMuscle(model.muscles[0].params, protocol, [&](const SingleMuscleRow& r) {
    ASSERT_LT(k, arm_l_CE.size());
    EXPECT_NEAR(r.l_CE, arm_l_CE[k], 1e-8) << "t " << r.t;
    ++k;
  });
  EXPECT_EQ(k, arm_l_CE.size());
}

}  // namespace
}  // namespace ehtm
