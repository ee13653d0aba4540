// lib/model/osim_reader: OpenSim's Arm26 (models/opensim/arm26.osim),
// checked against figures given independently of the file (the elbow's
// centre and axis and the triceps cylinder's radius as the Holzbaur (2005)
// elbow data's README states them, Holzbaur's muscle forces); OpenSim's
// Leg6Dof9Musc; one small model in both formats, read to the same model; the
// unsupported and malformed inputs, each an InputError that names the element
// and where it sits; and cut or corrupted files, never more than an
// InputError.

#include "model/osim_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "common/input_error.h"
#include "common/input_file.h"
#include "test_support.h"

namespace ehtm {
namespace {

std::string arm26Path() {
  return test::sourcePath("models/opensim/arm26.osim");
}

const Joint& jointNamed(const MultibodyModel& m, const std::string& name) {
  for (const Joint& j : m.joints)
    if (j.name == name) return j;
  throw std::runtime_error("no joint " + name);
}

const ModelMuscle& muscleNamed(const MultibodyModel& m, const std::string& name) {
  for (const ModelMuscle& x : m.muscles)
    if (x.name == name) return x;
  throw std::runtime_error("no muscle " + name);
}

TEST(OsimReader, Arm26HasItsBodiesJointsCoordinatesWrapsAndMuscles) {
  const OsimModel read = readOsim(arm26Path());
  const MultibodyModel& m = read.model;
  EXPECT_EQ(m.name, "arm26");
  EXPECT_NEAR(m.gravity_m_s2[1], -9.8066, 1e-12);
  ASSERT_EQ(m.bodies.size(), 3u);
  EXPECT_EQ(m.bodies[0].name, "base");
  EXPECT_EQ(m.bodies[2].name, "r_ulna_radius_hand");
  // The README's lumped forearm: 1.5343 kg.
  EXPECT_NEAR(m.bodies[2].mass_kg, 1.5343, 1e-4);

  ASSERT_EQ(m.joints.size(), 3u);
  EXPECT_EQ(jointNamed(m, "offset").kind, JointKind::kWeld);
  EXPECT_EQ(jointNamed(m, "offset").parent.body, kGroundBody);
  EXPECT_EQ(jointNamed(m, "offset").parent.translation_m[1], 0.8);
  const Joint& elbow = jointNamed(m, "r_elbow");
  EXPECT_EQ(elbow.kind, JointKind::kCustom);
  EXPECT_EQ(elbow.parent.body, "r_humerus");
  EXPECT_EQ(elbow.child.body, "r_ulna_radius_hand");
  // The README's elbow centre (0.0061, -0.2904, -0.0123) and axis (0.0494,
  // 0.0366, 0.9981) in the humerus frame.
  EXPECT_NEAR(elbow.parent.translation_m[0], 0.0061, 1e-12);
  EXPECT_NEAR(elbow.parent.translation_m[1], -0.2904, 1e-12);
  EXPECT_NEAR(elbow.parent.translation_m[2], -0.0123, 1e-12);
  const TransformAxis& flex = elbow.transform[0];
  ASSERT_TRUE(flex.coordinate.has_value());
  EXPECT_NEAR(flex.axis[0], 0.0494, 1e-4);
  EXPECT_NEAR(flex.axis[1], 0.0366, 1e-4);
  EXPECT_NEAR(flex.axis[2], 0.9981, 1e-4);
  EXPECT_NEAR(std::hypot(flex.axis[0], flex.axis[1], flex.axis[2]), 1.0, 1e-15);
  EXPECT_EQ(flex.function.value(0.7), 0.7);  // LinearFunction 1 0
  for (int k = 1; k < 6; ++k)
    EXPECT_FALSE(elbow.transform[k].coordinate.has_value()) << k;

  ASSERT_EQ(m.coordinates.size(), 2u);
  const Coordinate& c = m.coordinates[static_cast<std::size_t>(*flex.coordinate)];
  EXPECT_EQ(c.name, "r_elbow_flex");
  EXPECT_EQ(c.kind, CoordinateKind::kRotational);
  EXPECT_NEAR(c.range_max, 130 * M_PI / 180,
              1e-8);  // "Arm26 flexes the elbow only to 130 deg"
  EXPECT_EQ(c.range_min, 0.0);
  EXPECT_FALSE(c.locked);

  ASSERT_EQ(m.wrap_objects.size(), 4u);
  int cylinders = 0, ellipsoids = 0;
  for (const WrapObject& w : m.wrap_objects) {
    cylinders += w.kind == WrapKind::kCylinder;
    ellipsoids += w.kind == WrapKind::kEllipsoid;
    if (w.name == "TRI") {
      EXPECT_EQ(w.frame.body, "r_humerus");
      EXPECT_EQ(w.radius_m, 0.016);  // the README's 16 mm
      EXPECT_EQ(w.quadrant, WrapQuadrant::kAll);
    }
    if (w.name == "BIClonghh") {
      EXPECT_EQ(w.quadrant, WrapQuadrant::kMinusY);
    }
  }
  EXPECT_EQ(cylinders, 2);
  EXPECT_EQ(ellipsoids, 2);

  // Six muscles, Holzbaur's forces (the README's table).
  ASSERT_EQ(m.muscles.size(), 6u);
  const ModelMuscle& tri = muscleNamed(m, "TRIlong");
  EXPECT_EQ(tri.source.class_name, "Thelen2003Muscle");
  EXPECT_NEAR(tri.F_max_N, 798.52, 1e-9);
  EXPECT_NEAR(tri.l_CEopt_m, 0.1340, 1e-12);
  EXPECT_NEAR(tri.l_SEE0_m, 0.1430, 1e-12);
  EXPECT_NEAR(tri.source.pennation_at_optimal_rad, 12 * M_PI / 180, 1e-8);
  ASSERT_EQ(tri.points.size(), 5u);
  EXPECT_EQ(tri.points.front().body, "base");
  EXPECT_EQ(tri.points.back().body, "r_ulna_radius_hand");
  ASSERT_EQ(tri.wraps.size(), 3u);
  EXPECT_EQ(m.wrap_objects[static_cast<std::size_t>(tri.wraps[0].wrap_object)].name,
            "TRI");
  EXPECT_NEAR(muscleNamed(m, "BRA").F_max_N, 987.26, 1e-9);
  std::size_t points = 0;
  for (const ModelMuscle& x : m.muscles) points += x.points.size();
  EXPECT_EQ(points, 32u);

  // The markers and the probes are skipped and said so.
  bool markers = false;
  for (const std::string& s : read.ignored)
    markers |= s.rfind("MarkerSet (3 objects)", 0) == 0;
  EXPECT_TRUE(markers);
}

// OpenSim's planar leg: a translational pelvis, the patella coupled to the
// knee, conditional and moving path points, functions inside multipliers.
TEST(OsimReader, Leg6Dof9MuscHasItsCouplerAndItsConditionalAndMovingPoints) {
  const OsimModel read = readOsim(test::sourcePath("models/opensim/leg6dof9musc.osim"));
  const MultibodyModel& m = read.model;
  EXPECT_EQ(m.bodies.size(), 7u);
  EXPECT_EQ(m.joints.size(), 7u);
  ASSERT_EQ(m.coordinates.size(), 7u);
  EXPECT_EQ(m.coordinates[static_cast<std::size_t>(m.coordinateIndex("pelvis_tx"))].kind,
            CoordinateKind::kTranslational);
  EXPECT_EQ(
      m.coordinates[static_cast<std::size_t>(m.coordinateIndex("knee_angle_r"))].kind,
      CoordinateKind::kRotational);
  ASSERT_EQ(m.couplers.size(), 1u);
  EXPECT_EQ(m.couplers[0].dependent, m.coordinateIndex("knee_angle_pat_r"));
  EXPECT_EQ(m.couplers[0].independent, m.coordinateIndex("knee_angle_r"));
  EXPECT_EQ(m.couplers[0].function.value(-0.7), -0.7);  // LinearFunction 1 0, scale 1
  ASSERT_EQ(m.muscles.size(), 9u);
  const ModelMuscle& psoas = muscleNamed(m, "psoas_r");
  const ModelPathPoint& p3 = psoas.points[2];
  EXPECT_EQ(p3.name, "psoas_r-P3");
  EXPECT_EQ(p3.kind, PathPointKind::kConditional);
  EXPECT_EQ(p3.coordinate, m.coordinateIndex("hip_flexion_r"));
  EXPECT_EQ(p3.range_min, -1.5708);
  EXPECT_NEAR(p3.range_max, 0.785398, 1e-12);
  const ModelMuscle& rf = muscleNamed(m, "rect_fem_r");
  const ModelPathPoint* moving = nullptr;
  for (const ModelPathPoint& p : rf.points)
    if (p.name == "rect_fem_r-P3") moving = &p;
  ASSERT_NE(moving, nullptr);
  EXPECT_EQ(moving->kind, PathPointKind::kMoving);
  EXPECT_EQ(moving->moving_coordinates[0], m.coordinateIndex("knee_angle_r"));
  // The splines pass through their knots: x at knee angle 0 is the file's
  // 0.0693987, and z is constant (two equal knots).
  EXPECT_NEAR(moving->moving[0]->value(0.0), 0.0693987, 1e-15);
  EXPECT_NEAR(moving->moving[2]->value(-1.0), 0.00157322, 1e-15);
  EXPECT_EQ(read.ignored, std::vector<std::string>{"MarkerSet (12 objects)"});
  // The toes' planar inertia (0 0 I_zz) is made physical, about z unchanged.
  ASSERT_EQ(read.adjusted.size(), 1u);
  EXPECT_NE(read.adjusted[0].find("Body 'toes_r'/inertia"), std::string::npos)
      << read.adjusted[0];
  const Body& toes = m.bodies[static_cast<std::size_t>(m.bodyIndex("toes_r"))];
  EXPECT_EQ(toes.inertia_kg_m2[2], 0.00090462);
  EXPECT_EQ(toes.inertia_kg_m2[0], 0.00090462 / 2);
  EXPECT_EQ(toes.inertia_kg_m2[1], 0.00090462 / 2);
}

// The two formats of the same model read to the same model.
TEST(OsimReader, TheThreeAndFourFormatsOfOneModelReadAlike) {
  const MultibodyModel a =
      readOsim(test::sourcePath("tests/data/osim/pendulum_4x.osim")).model;
  const MultibodyModel b =
      readOsim(test::sourcePath("tests/data/osim/pendulum_3x.osim")).model;
  for (const MultibodyModel* m : {&a, &b}) {
    SCOPED_TRACE(m->source);
    ASSERT_EQ(m->bodies.size(), 1u);
    EXPECT_EQ(m->bodies[0].mass_kg, 2.0);
    EXPECT_EQ(m->bodies[0].com_m[1], -0.25);
    const std::array<double, 6> inertia{0.01, 0.002, 0.011, 0.0001, 0.0002, 0.0003};
    EXPECT_EQ(m->bodies[0].inertia_kg_m2, inertia);
    ASSERT_EQ(m->joints.size(), 1u);
    const Joint& j = m->joints[0];
    EXPECT_EQ(j.kind, JointKind::kCustom);
    EXPECT_EQ(j.parent.body, kGroundBody);
    EXPECT_EQ(j.parent.translation_m[1], 1.0);
    EXPECT_EQ(j.parent.orientation_rad[2], 0.2);
    EXPECT_EQ(j.child.body, "link");
    EXPECT_EQ(j.child.translation_m[1], 0.05);
    EXPECT_EQ(j.transform[0].axis[2], 1.0);  // "0 0 2", normalised
    // translation1: SimmSpline through (x + 1)^2 / 1000 at four knots
    // reproduces it; the coordinate stays rotational (it drives rotation1).
    EXPECT_NEAR(j.transform[3].function.value(0.5), 2.25e-3, 1e-15);
    EXPECT_EQ(j.transform[4].function.value(0.5), 0.002);
    ASSERT_EQ(m->coordinates.size(), 1u);
    const Coordinate& c = m->coordinates[0];
    EXPECT_EQ(c.name, "swing");
    EXPECT_EQ(c.kind, CoordinateKind::kRotational);
    EXPECT_EQ(c.default_value, 0.3);
    EXPECT_EQ(c.range_min, -1.0);
    EXPECT_EQ(c.range_max, 2.0);
    EXPECT_TRUE(c.clamped);
    ASSERT_EQ(m->wrap_objects.size(), 1u);
    EXPECT_EQ(m->wrap_objects[0].kind, WrapKind::kSphere);
    EXPECT_EQ(m->wrap_objects[0].quadrant, WrapQuadrant::kPlusX);
    EXPECT_EQ(m->wrap_objects[0].frame.orientation_rad[2], 0.1);
    ASSERT_EQ(m->muscles.size(), 1u);
    const ModelMuscle& mu = m->muscles[0];
    EXPECT_EQ(mu.F_max_N, 500.0);
    ASSERT_EQ(mu.points.size(), 3u);
    EXPECT_EQ(mu.points[0].body, kGroundBody);
    EXPECT_EQ(mu.points[1].kind, PathPointKind::kConditional);
    EXPECT_EQ(mu.points[1].coordinate, 0);
    EXPECT_EQ(mu.points[1].range_max, 1.5);
    const ModelPathPoint& moving = mu.points[2];
    EXPECT_EQ(moving.kind, PathPointKind::kMoving);
    EXPECT_NEAR(moving.moving[0]->value(0.5), 2 * 0.025,
                1e-15);  // 2 x (0.01 + 0.5 x 0.01)
    EXPECT_EQ(moving.moving[1]->value(0.5), -0.3);
    EXPECT_EQ(moving.moving[2]->value(0.0), 0.01);
    EXPECT_EQ(moving.moving_coordinates[2], 0);
    ASSERT_EQ(mu.wraps.size(), 1u);
    EXPECT_EQ(mu.wraps[0].range_begin, 1);
    EXPECT_EQ(mu.wraps[0].range_end, 2);
  }
  EXPECT_EQ(a.muscles[0].source.class_name, "Millard2012EquilibriumMuscle");
  EXPECT_EQ(b.muscles[0].source.class_name, "Thelen2003Muscle");
}

// The 4.x pendulum with edits (each text replaced once, in turn).
std::string pendulumWith(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string s = readInputFile(test::sourcePath("tests/data/osim/pendulum_4x.osim"));
  for (const auto& [from, to] : edits) {
    const auto at = s.find(from);
    if (at == std::string::npos)
      throw std::runtime_error("no '" + from + "' in the fixture");
    s.replace(at, from.size(), to);
  }
  return s;
}
std::string pendulumWith(const std::string& from, const std::string& to) {
  return pendulumWith({{from, to}});
}

void expectInputError(const std::string& text, const std::vector<std::string>& parts) {
  try {
    parseOsim(text, "edited.osim");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("edited.osim: ", 0), 0u) << what;
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
  }
}

TEST(OsimReader, WhatCannotBeModelledIsAnInputErrorNamingTheElementAndWhereItSits) {
  expectInputError(
      pendulumWith({{"<WrapSphere name=\"knob\">", "<WrapTorus name=\"knob\">"},
                    {"</WrapSphere>", "</WrapTorus>"}}),
      {"WrapTorus 'knob'", "Body 'link'/WrapObjectSet", "not supported"});
  expectInputError(
      pendulumWith({{"<CustomJoint name=\"hinge\">", "<BallJoint name=\"hinge\">"},
                    {"</CustomJoint>", "</BallJoint>"}}),
      {"Model/JointSet 'jointset'/BallJoint 'hinge'", "not supported"});
  expectInputError(
      pendulumWith("<MarkerSet name=\"markerset\">",
                   "<ConstraintSet><objects><WeldConstraint name=\"glue\" /></objects>"
                   "</ConstraintSet><MarkerSet name=\"markerset\">"),
      {"ConstraintSet/WeldConstraint 'glue'", "not supported"});
  expectInputError(
      pendulumWith(
          "<MarkerSet name=\"markerset\">",
          "<ForceSet><objects><HuntCrossleyForce name=\"floor\" /></objects></ForceSet>"
          "<MarkerSet name=\"markerset\">"),
      {"HuntCrossleyForce 'floor'", "contact"});
  expectInputError(pendulumWith("<tendon_slack_length>0.2</tendon_slack_length>", ""),
                   {"Millard2012EquilibriumMuscle 'flexor'", "tendon_slack_length"});
  expectInputError(pendulumWith("<mass>2</mass>", "<mass>two</mass>"),
                   {"Body 'link'/mass", "'two'"});
  expectInputError(pendulumWith("<mass>2</mass>", "<mass>1e999</mass>"),
                   {"Body 'link'/mass"});
  expectInputError(pendulumWith("<radius>0.03</radius>", "<radius>-0.03</radius>"),
                   {"WrapSphere 'knob'", "positive"});
  expectInputError(
      pendulumWith("<wrap_object>knob</wrap_object>", "<wrap_object>k</wrap_object>"),
      {"PathWrap 'flexor-knob'/wrap_object", "'k'"});
  expectInputError(
      pendulumWith(
          "/bodyset/link</socket_parent_frame>\n                  <location>0.03",
          "/bodyset/femur</socket_parent_frame>\n                  <location>0.03"),
      {"ConditionalPathPoint 'via'", "'/bodyset/femur'"});
  expectInputError(pendulumWith("<length_units>meters", "<length_units>millimeters"),
                   {"length_units", "millimeters"});
  expectInputError(pendulumWith("<quadrant>+x</quadrant>", "<quadrant>up</quadrant>"),
                   {"WrapSphere 'knob'/quadrant", "'up'"});
  // The list: a missing body, a dangling socket, a NaN inertia, a
  // zero radius, a spline of one point, a range with min > max.
  expectInputError(pendulumWith("<socket_parent>/bodyset/link</socket_parent>",
                                "<socket_parent>/bodyset/arm</socket_parent>"),
                   {"'/bodyset/arm'"});
  expectInputError(
      pendulumWith("<socket_parent_frame>ground_offset</socket_parent_frame>",
                   "<socket_parent_frame>nowhere</socket_parent_frame>"),
      {"CustomJoint 'hinge'", "'nowhere'"});
  expectInputError(pendulumWith("<inertia>0.01 0.002", "<inertia>nan 0.002"),
                   {"Body 'link'/inertia", "nan"});
  expectInputError(pendulumWith("<radius>0.03</radius>", "<radius>0</radius>"),
                   {"WrapSphere 'knob'", "positive"});
  expectInputError(
      pendulumWith("<x>-1 0 1 2</x><y>0 0.001 0.004 0.009</y>", "<x>-1</x><y>0</y>"),
      {"SimmSpline", "point"});
  expectInputError(pendulumWith("<range>-1 2</range>", "<range>2 -1</range>"),
                   {"Coordinate 'swing'", "range"});
  expectInputError(
      pendulumWith("<Model name=\"pendulum\">", "<Model name=\"pendulum\"><oops>"),
      {"not a readable XML document"});
  expectInputError("<Something />", {"OpenSimDocument"});
}

// Simbody's general mobilizer needs independent axes: an axis that moves
// nothing is turned away from its twin (as OpenSim does, and said so); two
// that move are an input error.
TEST(OsimReader, AJointsAxesAreMadeIndependentOrRefused) {
  const OsimModel m = parseOsim(
      pendulumWith(
          "<axis>1 0 0</axis>\n              <Constant name=\"function\"><value>0",
          "<axis>0 0 1</axis>\n              <Constant name=\"function\"><value>0"),
      "edited.osim");
  const Vec3 x{1, 0, 0};
  EXPECT_EQ(m.model.joints[0].transform[2].axis, x);
  ASSERT_EQ(m.adjusted.size(), 1u);
  EXPECT_NE(m.adjusted[0].find("rotation3"), std::string::npos) << m.adjusted[0];
  expectInputError(
      pendulumWith(
          "<axis>0 1 0</axis>\n              <Constant name=\"function\"><value>0.002",
          "<axis>2 0 0</axis>\n              <Constant name=\"function\"><value>0.002"),
      {"CustomJoint 'hinge'", "translation1 and translation2", "parallel"});
}

// A model without muscles is a model: passive dynamics under gravity.
TEST(OsimReader, AModelWithoutMusclesIsValid) {
  std::string s = readInputFile(test::sourcePath("tests/data/osim/pendulum_4x.osim"));
  const auto begin = s.find("<ForceSet"), end = s.find("</ForceSet>") + 11;
  s.erase(begin, end - begin);
  const OsimModel m = parseOsim(s, "no_muscles.osim");
  EXPECT_TRUE(m.model.muscles.empty());
  EXPECT_EQ(m.model.joints.size(), 1u);
}

// Arm26 cut short at many places, and with bytes overwritten (seeded): an
// InputError or a model, never a crash or another exception.
TEST(OsimReader, CutAndCorruptedFilesAreInputErrorsAtWorst) {
  const std::string text = readInputFile(test::sourcePath("models/opensim/arm26.osim"));
  ASSERT_GT(text.size(), 10000u);
  int errors = 0;
  const auto tryParse = [&](const std::string& t) {
    try {
      parseOsim(t, "cut.osim");
    } catch (const InputError&) {
      ++errors;
    }
  };
  for (std::size_t n = 0; n < text.size(); n += 997) tryParse(text.substr(0, n));
  test::Random random(20261218);  // seed of the byte flips
  const char bytes[] = "<>/\"= 0.e-x";
  for (int k = 0; k < 300; ++k) {
    std::string t = text;
    for (int flip = 0; flip < 3; ++flip) {
      const std::uint64_t x = random.bits();
      t[(x >> 33) % t.size()] = bytes[(x >> 13) % (sizeof bytes - 1)];
    }
    tryParse(t);
  }
  EXPECT_GT(errors, 100);
}

TEST(OsimReader, AMissingFileNamesIt) {
  try {
    readOsim("/nonexistent/model.osim");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.osim"), std::string::npos);
  }
}

}  // namespace
}  // namespace ehtm
