// lib/multibody/simbody_model: the Simbody system built from a model read
// from .osim, against closed forms. Arm26's elbow turns the forearm about the
// file's axis through the file's centre; a custom joint's translation
// functions move the child along the parent frame's axes; a compound
// pendulum swings with its analytic period; passive runs keep their energy;
// the patella stays coupled to the knee; a locked coordinate stays put.

#include "multibody/simbody_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

#include "common/input_error.h"
#include "model/osim_reader.h"
#include "test_support.h"

namespace ehtm {
namespace {

MultibodyModel readModel(const std::string& relative) {
  return readOsim(test::sourcePath(relative)).model;
}

// The rotation and the origin of `child` in `parent`'s frame.
SimTK::Transform relative(const SimbodyModel& m, const SimTK::State& s,
                          const std::string& parent, const std::string& child) {
  return ~m.body(parent).getBodyTransform(s) * m.body(child).getBodyTransform(s);
}

// Each coordinate at a random value in its range and a random speed in
// [-5, 5]: (coordinate, q, u).
std::vector<std::tuple<int, double, double>> randomState(const MultibodyModel& model,
                                                         test::Random& random) {
  std::vector<std::tuple<int, double, double>> out;
  for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
    const Coordinate& k = model.coordinates[c];
    const double q = random.uniform(k.range_min, k.range_max);
    out.emplace_back(static_cast<int>(c), q, random.uniform(-5, 5));
  }
  return out;
}

double totalEnergy(const SimbodyModel& m, const SimTK::State& s) {
  m.system().realize(s, SimTK::Stage::Dynamics);
  return m.system().calcEnergy(s);
}

TEST(SimbodyModel, Arm26sElbowTurnsTheForearmAboutTheFilesAxisThroughItsCentre) {
  const SimbodyModel m(readModel("models/opensim/arm26.osim"));
  const int elbow = m.model().coordinateIndex("r_elbow_flex");
  const Joint& j = m.model().joints[2];
  ASSERT_EQ(j.name, "r_elbow");
  const SimTK::UnitVec3 axis(SimTK::Vec3(j.transform[0].axis[0], j.transform[0].axis[1],
                                         j.transform[0].axis[2]));
  for (double q : {0.0, 0.4, 1.1, 2.0}) {
    SimTK::State s = m.defaultState();
    m.setCoordinate(s, elbow, q);
    m.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X = relative(m, s, "r_humerus", "r_ulna_radius_hand");
    // The forearm's origin is the joint's centre, whatever the angle.
    EXPECT_NEAR(X.p()[0], 0.0061, 1e-15);
    EXPECT_NEAR(X.p()[1], -0.2904, 1e-15);
    EXPECT_NEAR(X.p()[2], -0.0123, 1e-15);
    const SimTK::Rotation expected(q, axis);
    EXPECT_LT(SimTK::max(SimTK::abs(X.R().asMat33() - expected.asMat33())), 1e-14) << q;
    EXPECT_EQ(m.coordinate(s, elbow), q);
  }
}

// pendulum_4x.osim: rotation1 about z by q, translation1 along x by
// (q + 1)^2 / 1000 (its SimmSpline), translation2 0.002 along y; the parent
// frame sits at (0, 1, 0) turned 0.2 about z, the child's 0.05 above the
// link's origin.
TEST(SimbodyModel, ACustomJointsTranslationsMoveTheChildAlongTheParentFramesAxes) {
  const SimbodyModel m(readModel("tests/data/osim/pendulum_4x.osim"));
  for (double q : {-0.5, 0.0, 0.7, 1.6}) {
    SimTK::State s = m.defaultState();
    m.setCoordinate(s, 0, q);
    m.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X_GF(SimTK::Rotation(0.2, SimTK::ZAxis), SimTK::Vec3(0, 1, 0));
    const SimTK::Transform X_FM(SimTK::Rotation(q, SimTK::ZAxis),
                                SimTK::Vec3((q + 1) * (q + 1) / 1000, 0.002, 0));
    const SimTK::Transform X_BM(SimTK::Vec3(0, 0.05, 0));  // no rotation
    const SimTK::Transform expected = X_GF * X_FM * ~X_BM;
    const SimTK::Transform X = m.body("link").getBodyTransform(s);
    EXPECT_LT((X.p() - expected.p()).norm(), 1e-15) << q;
    EXPECT_LT(SimTK::max(SimTK::abs(X.R().asMat33() - expected.R().asMat33())), 1e-15)
        << q;
  }
}

// A compound pendulum on a pin: small swings have the period
// 2 pi sqrt(I_O / (m g d)) (1 + theta0^2 / 16 + ...), and its energy stays.
TEST(SimbodyModel, ACompoundPendulumSwingsWithItsAnalyticPeriod) {
  MultibodyModel model;
  model.name = "compound pendulum";
  model.gravity_m_s2 = {0, -9.81, 0};
  const double mass = 1.3, d = 0.4, I_c = 0.02;
  model.bodies.push_back({"rod", mass, {0, -d, 0}, {I_c, I_c, I_c, 0, 0, 0}});
  Joint pin;
  pin.name = "pivot";
  pin.kind = JointKind::kPin;
  pin.parent.body = kGroundBody;
  pin.child.body = "rod";
  pin.coordinates = {0};
  model.joints.push_back(pin);
  const double theta0 = 0.01;
  model.coordinates.push_back(
      {"swing", CoordinateKind::kRotational, theta0, -3, 3, false, false});
  const SimbodyModel m(model);
  SimTK::State s = m.defaultState();
  const double E0 = totalEnergy(m, s);
  SimTK::RungeKuttaMersonIntegrator integ(m.system());
  integ.setAccuracy(1e-11);
  SimTK::TimeStepper ts(m.system(), integ);
  ts.initialize(s);
  // Find the first downward zero crossing and the next one by bisection on
  // the dense output's steps.
  std::vector<double> crossings;
  double t_prev = 0, q_prev = theta0;
  while (crossings.size() < 3 && integ.getTime() < 10) {
    ts.stepTo(integ.getTime() + 1e-3);
    const double q = m.coordinate(integ.getState(), 0), t = integ.getTime();
    if (q_prev > 0 && q <= 0)
      crossings.push_back(t_prev + (t - t_prev) * q_prev / (q_prev - q));
    t_prev = t;
    q_prev = q;
  }
  ASSERT_EQ(crossings.size(), 3u);
  const double period = crossings[2] - crossings[1];
  const double expected = 2 * M_PI * std::sqrt((I_c + mass * d * d) / (mass * 9.81 * d)) *
                          (1 + theta0 * theta0 / 16);
  // The crossings are interpolated linearly over 1 ms: exact to about
  // (1 ms)^2 curvature, far below the amplitude correction (6e-6).
  EXPECT_NEAR(period / expected, 1.0, 1e-7);
  EXPECT_NEAR(totalEnergy(m, integ.getState()), E0, 1e-9 * std::fabs(E0) + 1e-12);
}

// Passive runs under gravity: Arm26 from a raised posture, the leg falling
// with its pelvis free and its patella coupled to the knee.
// Arm26 without muscles is a two-link pendulum: the same arm built by hand
// from the file's numbers with Simbody's Pin mobilizers has the same
// accelerations at every state.
TEST(SimbodyModel, Arm26IsTheTwoLinkPendulumItsNumbersDescribe) {
  const MultibodyModel model = readModel("models/opensim/arm26.osim");
  const SimbodyModel m(model);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity(
      forces, matter,
      SimTK::Vec3(model.gravity_m_s2[0], model.gravity_m_s2[1], model.gravity_m_s2[2]));
  const auto massOf = [&](const std::string& name) {
    const Body& b = model.bodies[static_cast<std::size_t>(model.bodyIndex(name))];
    const SimTK::Vec3 com(b.com_m[0], b.com_m[1], b.com_m[2]);
    const auto& I = b.inertia_kg_m2;
    const SimTK::Inertia about_com(SimTK::Vec3(I[0], I[1], I[2]),
                                   SimTK::Vec3(I[3], I[4], I[5]));
    return SimTK::MassProperties(b.mass_kg, com,
                                 about_com.shiftFromMassCenter(com, b.mass_kg));
  };
  std::map<std::string, SimTK::MobilizedBody> built{{"ground", matter.Ground()}};
  std::vector<SimTK::MobilizedBody::Pin> pins;
  for (const Joint& j : model.joints) {
    const SimTK::Body::Rigid body(massOf(j.child.body));
    const SimTK::Transform X_PF = frameTransform(j.parent),
                           X_BM = frameTransform(j.child);
    if (j.kind == JointKind::kWeld) {
      built.emplace(j.child.body, SimTK::MobilizedBody::Weld(built.at(j.parent.body),
                                                             X_PF, body, X_BM));
      continue;
    }
    // One rotation about an axis of the parent frame, the rest constant 0:
    // a pin about that axis (frames turned so that their z is the axis).
    ASSERT_EQ(j.kind, JointKind::kCustom);
    for (int k = 1; k < 6; ++k)
      ASSERT_FALSE(j.transform[static_cast<std::size_t>(k)].coordinate);
    const Vec3& a = j.transform[0].axis;
    const SimTK::Rotation R_z(SimTK::UnitVec3(a[0], a[1], a[2]), SimTK::ZAxis);
    pins.emplace_back(built.at(j.parent.body), X_PF * SimTK::Transform(R_z), body,
                      X_BM * SimTK::Transform(R_z));
    built.emplace(j.child.body, pins.back());
  }
  ASSERT_EQ(pins.size(), 2u);
  system.realizeTopology();
  SimTK::State hand = system.getDefaultState();
  SimTK::State read = m.defaultState();
  test::Random random(20261218);
  for (int trial = 0; trial < 20; ++trial) {
    for (const auto& [c, q, u] : randomState(model, random)) {
      m.setCoordinate(read, c, q);
      m.setSpeed(read, c, u);
      pins[static_cast<std::size_t>(c)].setOneQ(hand, 0, q);
      pins[static_cast<std::size_t>(c)].setOneU(hand, 0, u);
    }
    m.system().realize(read, SimTK::Stage::Acceleration);
    system.realize(hand, SimTK::Stage::Acceleration);
    for (int c = 0; c < 2; ++c) {
      const double udot_read = read.getUDot()[m.uIndex(read, c)];
      const double udot_hand = pins[static_cast<std::size_t>(c)].getOneUDot(hand, 0);
      EXPECT_NEAR(udot_read, udot_hand, 1e-12 * (1 + std::fabs(udot_hand)))
          << trial << " " << c;
    }
    const SimTK::Vec3 hand_tip =
        pins[1].findStationLocationInGround(hand, SimTK::Vec3(0, -0.3, 0));
    const SimTK::Vec3 read_tip =
        m.body("r_ulna_radius_hand")
            .findStationLocationInGround(read, SimTK::Vec3(0, -0.3, 0));
    EXPECT_NEAR((hand_tip - read_tip).norm(), 0.0, 1e-14);
  }
}

// Arm26's custom joints only turn about one axis each: built as Pins, they
// move as Simbody's general FunctionBased mobilizer of the same functions
// does (forced here by writing the identity as a multiplier of it).
TEST(SimbodyModel, APinShapedCustomJointMovesAsTheGeneralMobilizer) {
  const MultibodyModel model = readModel("models/opensim/arm26.osim");
  MultibodyModel general = model;
  int custom = 0;
  for (Joint& j : general.joints) {
    if (j.kind != JointKind::kCustom || !j.transform[0].coordinate) continue;
    j.transform[0].function =
        CoordinateFunction::multiplier(j.transform[0].function, 1.0);
    ++custom;
  }
  ASSERT_EQ(custom, 2);
  const SimbodyModel pins(model), functions(general);
  SimTK::State a = pins.defaultState(), b = functions.defaultState();
  test::Random random(7);
  for (int trial = 0; trial < 20; ++trial) {
    for (const auto& [c, q, u] : randomState(model, random)) {
      pins.setCoordinate(a, c, q);
      pins.setSpeed(a, c, u);
      functions.setCoordinate(b, c, q);
      functions.setSpeed(b, c, u);
    }
    pins.system().realize(a, SimTK::Stage::Acceleration);
    functions.system().realize(b, SimTK::Stage::Acceleration);
    for (int c = 0; c < 2; ++c) {
      const double udot = b.getUDot()[functions.uIndex(b, c)];
      EXPECT_NEAR(a.getUDot()[pins.uIndex(a, c)], udot, 1e-12 * (1 + std::fabs(udot)))
          << trial << " " << c;
    }
    for (const Body& body : model.bodies) {
      const SimTK::Transform X_a = pins.body(body.name).getBodyTransform(a),
                             X_b = functions.body(body.name).getBodyTransform(b);
      EXPECT_NEAR((X_a.p() - X_b.p()).norm(), 0.0, 1e-15) << body.name;
      EXPECT_NEAR((X_a.R().asMat33() - X_b.R().asMat33()).norm(), 0.0, 1e-14)
          << body.name;
    }
  }
}

TEST(SimbodyModel, PassiveRunsKeepTheirEnergyAndTheirCouplers) {
  for (const char* file :
       {"models/opensim/arm26.osim", "models/opensim/leg6dof9musc.osim"}) {
    SCOPED_TRACE(file);
    const SimbodyModel m(readModel(file));
    SimTK::State s = m.defaultState();
    for (std::size_t c = 0; c < m.model().coordinates.size(); ++c) {
      const Coordinate& k = m.model().coordinates[c];
      if (k.kind == CoordinateKind::kRotational)  // a third into each range
        m.setCoordinate(s, static_cast<int>(c),
                        k.range_min + (k.range_max - k.range_min) / 3);
    }
    SimTK::Assembler(m.system()).setAccuracy(1e-12).assemble(s);
    const double E0 = totalEnergy(m, s);
    SimTK::RungeKuttaMersonIntegrator integ(m.system());
    integ.setAccuracy(1e-9);
    integ.setConstraintTolerance(1e-10);
    SimTK::TimeStepper ts(m.system(), integ);
    ts.initialize(s);
    ts.stepTo(0.5);
    const SimTK::State& end = integ.getState();
    double moved = 0;
    for (std::size_t c = 0; c < m.model().coordinates.size(); ++c)
      moved = std::max(moved, std::fabs(m.coordinate(end, static_cast<int>(c)) -
                                        m.coordinate(s, static_cast<int>(c))));
    EXPECT_GT(moved, 0.1);  // it fell
    EXPECT_NEAR(totalEnergy(m, end), E0, 1e-6 * (1 + std::fabs(E0)));
    for (const CoordinateCoupler& c : m.model().couplers) {
      EXPECT_NEAR(m.coordinate(end, c.dependent),
                  c.function.value(m.coordinate(end, c.independent)), 1e-8);
    }
  }
}

TEST(SimbodyModel, ALockedCoordinateStaysAtItsDefault) {
  MultibodyModel model = readModel("models/opensim/arm26.osim");
  const int elbow = model.coordinateIndex("r_elbow_flex");
  model.coordinates[static_cast<std::size_t>(elbow)].locked = true;
  model.coordinates[static_cast<std::size_t>(elbow)].default_value = 1.0;
  const SimbodyModel m(model);
  SimTK::State s = m.defaultState();
  m.setCoordinate(s, model.coordinateIndex("r_shoulder_elev"), 0.8);
  SimTK::RungeKuttaMersonIntegrator integ(m.system());
  integ.setAccuracy(1e-8);
  SimTK::TimeStepper ts(m.system(), integ);
  ts.initialize(s);
  ts.stepTo(0.5);
  EXPECT_NEAR(m.coordinate(integ.getState(), elbow), 1.0, 1e-9);
  EXPECT_LT(m.coordinate(integ.getState(), model.coordinateIndex("r_shoulder_elev")),
            0.7);
}

TEST(SimbodyModel, ABodyWithoutAJointOrAnUnconnectedJointIsAnInputError) {
  MultibodyModel model = readModel("tests/data/osim/pendulum_4x.osim");
  MultibodyModel flat = model;
  flat.bodies[0].inertia_kg_m2 = {0, 0, 1, 0, 0, 0};  // not physical: Simbody refuses it
  EXPECT_THROW(SimbodyModel{flat}, InputError);
  model.bodies.push_back({"loose", 1.0, {0, 0, 0}, {1, 1, 1, 0, 0, 0}});
  EXPECT_THROW(SimbodyModel{model}, InputError);
  model.joints[0].parent.body = "loose";
  Joint back = model.joints[0];
  back.name = "back";
  back.parent.body = "link";
  back.child.body = "loose";
  back.coordinates.clear();
  back.kind = JointKind::kWeld;
  model.joints.push_back(back);
  try {
    SimbodyModel{model};
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not connected to the ground"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ehtm
