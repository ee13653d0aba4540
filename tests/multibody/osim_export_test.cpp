// lib/model/osim_writer and lib/multibody/osim_export: both bundled arms go
// out as OpenSim 4.0 documents and read back with the same l_MTU and moment
// arms to 1e-9 m at 50 postures over the whole range, past the triceps'
// 180 deg of wrap too (its fixed sense becomes the quadrant -x; OpenSim's
// shorter way would flip it there); every element path of the document
// occurs in OpenSim's own examples and every socket names what it should;
// the tendon slack length keeps OpenSim's fibre at the EHTM's length.

#include <gtest/gtest.h>

#include <SimTKcommon.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "arm/arm_model.h"
#include "common/field_table.h"
#include "model/model_muscles.h"
#include "model/osim_writer.h"
#include "multibody/elbow_model.h"
#include "multibody/model_file.h"
#include "multibody/model_geometry.h"
#include "multibody/osim_export.h"
#include "muscle/muscle_file.h"
#include "test_support.h"

namespace ehtm {
namespace {

using SimTK::Xml::Element;

std::vector<std::vector<double>> postures(int n, double max_rad) {
  std::vector<std::vector<double>> q;
  for (int i = 0; i < n; ++i) q.push_back({max_rad * i / (n - 1)});
  return q;
}

TEST(OsimExport, BothArmsReadBackWithTheSameLengthsAndMomentArms) {
  for (const std::string& file : {test::kFemaleArm, test::kMaleArm}) {
    const ModelFile source = readModelFile(test::sourcePath(file));
    const std::string path = test::tempPath("export_" + source.model.name + ".osim");
    const OsimExport out = exportOsim(source.model, source.muscles, path);
    ASSERT_EQ(out.notes.size(), 3u);  // the three triceps' cylinders
    for (const WrapObject& w : out.model.wrap_objects)
      EXPECT_EQ(osimQuadrantName(w), "-x") << w.name;

    const ModelFile back = readModelFile(path);
    const auto q = postures(50, source.model.coordinates[0].range_max);
    const GeometryTable a = modelGeometry(source.model, q),
                        b = modelGeometry(back.model, q);
    ASSERT_EQ(a.columns, b.columns);
    double largest = 0;
    for (std::size_t i = 0; i < a.rows.size(); ++i)
      for (std::size_t c = 0; c < a.columns.size(); ++c)
        largest = std::max(largest, std::fabs(a.rows[i][c] - b.rows[i][c]));
    EXPECT_LT(largest, 1e-9) << file;
    // The EHTM comes back whole from the overrides file beside the export.
    for (std::size_t m = 0; m < source.muscles.size(); ++m) {
      EXPECT_EQ(muscleParametersToJson(back.muscles[m]),
                muscleParametersToJson(source.muscles[m]));
      EXPECT_DOUBLE_EQ(back.model.muscles[m].path_length_offset_m,
                       source.model.muscles[m].path_length_offset_m);
      // OpenSim's tendon slack is l_SEE0 - offset: its fibre at the EHTM's length.
      EXPECT_NEAR(back.model.muscles[m].l_SEE0_m,
                  source.muscles[m].l_SEE0 - source.model.muscles[m].path_length_offset_m,
                  1e-15);
    }
    // OpenSim's shorter way would flip the triceps past 180 deg of wrap.
    MultibodyModel shorter = out.model;
    for (WrapObject& w : shorter.wrap_objects) w.quadrant = WrapQuadrant::kAll;
    const std::vector<std::vector<double>> end{{source.model.coordinates[0].range_max}};
    const GeometryTable flipped = modelGeometry(shorter, end),
                        kept = modelGeometry(source.model, end);
    const auto column =
        std::find(kept.columns.begin(), kept.columns.end(), "TRLO_l_MTU_m");
    ASSERT_NE(column, kept.columns.end());
    const auto c = static_cast<std::size_t>(column - kept.columns.begin());
    EXPECT_GT(std::fabs(flipped.rows[0][c] - kept.rows[0][c]), 1e-4);
  }
}

void elementPaths(const Element& e, const std::string& prefix,
                  std::set<std::string>& out) {
  const std::string path = prefix + "/" + e.getElementTag();
  out.insert(path);
  for (Element child : const_cast<Element&>(e).getAllElements())
    elementPaths(child, path, out);
}

// Element paths with two of OpenSim 4's shared schemas folded: every
// muscle's GeometryPath is the one GeometryPath class, and the wrap objects
// belong to PhysicalFrame, which Ground and Body share (PhysicalFrame.h).
std::set<std::string> pathsOf(const std::string& file) {
  SimTK::Xml::Document doc(file);
  std::set<std::string> raw, out;
  elementPaths(doc.getRootElement(), "", raw);
  const std::string forces = "/OpenSimDocument/Model/ForceSet/objects/";
  const std::string ground = "/OpenSimDocument/Model/Ground/WrapObjectSet";
  for (std::string p : raw) {
    if (p.rfind(forces, 0) == 0) {
      const std::size_t at = p.find("/GeometryPath", forces.size());
      if (at != std::string::npos) p = forces + "<muscle>" + p.substr(at);
    }
    if (p.rfind(ground, 0) == 0)
      p = "/OpenSimDocument/Model/BodySet/objects/Body/WrapObjectSet" +
          p.substr(ground.size());
    out.insert(p);
  }
  return out;
}

TEST(OsimExport, TheDocumentUsesOnlyOpenSimsElementsAndItsSocketsResolve) {
  const ModelFile source = readModelFile(test::sourcePath(test::kFemaleArm));
  const std::string path = test::tempPath("export_schema.osim");
  exportOsim(source.model, source.muscles, path);
  std::set<std::string> known;
  for (const std::string& example :
       {test::sourcePath("models/opensim/arm26.osim"),
        test::dataPath("opensim/schema/double_pendulum.osim"),
        test::dataPath("opensim/schema/gait10dof18musc_millard_muscle.osim")})
    for (const std::string& p : pathsOf(example)) known.insert(p);
  const std::set<std::string> ours = pathsOf(path);
  for (const std::string& p : ours) EXPECT_TRUE(known.count(p)) << p;
  EXPECT_TRUE(
      ours.count("/OpenSimDocument/Model/ForceSet/objects/<muscle>/GeometryPath/"
                 "PathWrapSet/objects/PathWrap/wrap_object"));
  EXPECT_TRUE(
      ours.count("/OpenSimDocument/Model/ForceSet/objects/"
                 "Millard2012EquilibriumMuscle/tendon_slack_length"));

  SimTK::Xml::Document doc(path);
  Element root = doc.getRootElement();
  EXPECT_EQ(root.getRequiredAttributeValue("Version"), "40000");
  Element model = root.getRequiredElement("Model");
  std::set<std::string> bodies{"/ground"}, wraps;
  for (Element w : model.getRequiredElement("Ground")
                       .getRequiredElement("WrapObjectSet")
                       .getRequiredElement("objects")
                       .getAllElements())
    wraps.insert(w.getRequiredAttributeValue("name"));
  for (Element b : model.getRequiredElement("BodySet")
                       .getRequiredElement("objects")
                       .getAllElements()) {
    bodies.insert("/bodyset/" + b.getRequiredAttributeValue("name"));
    EXPECT_GT(b.getRequiredElementValueAs<double>("mass"), 0.0);
  }
  for (Element j : model.getRequiredElement("JointSet")
                       .getRequiredElement("objects")
                       .getAllElements()) {
    std::set<std::string> frames;
    for (Element f : j.getRequiredElement("frames").getAllElements()) {
      frames.insert(f.getRequiredAttributeValue("name"));
      EXPECT_TRUE(bodies.count(f.getRequiredElementValue("socket_parent")));
    }
    EXPECT_TRUE(frames.count(j.getRequiredElementValue("socket_parent_frame")));
    EXPECT_TRUE(frames.count(j.getRequiredElementValue("socket_child_frame")));
  }
  int muscles = 0;
  for (Element m : model.getRequiredElement("ForceSet")
                       .getRequiredElement("objects")
                       .getAllElements()) {
    ++muscles;
    EXPECT_EQ(m.getElementTag(), "Millard2012EquilibriumMuscle");
    Element path_element = m.getRequiredElement("GeometryPath");
    for (Element p : path_element.getRequiredElement("PathPointSet")
                         .getRequiredElement("objects")
                         .getAllElements())
      EXPECT_TRUE(bodies.count(p.getRequiredElementValue("socket_parent_frame")));
    if (Element set = path_element.getOptionalElement("PathWrapSet"); set.isValid()) {
      for (Element w : set.getRequiredElement("objects").getAllElements())
        EXPECT_TRUE(wraps.count(w.getRequiredElementValue("wrap_object")));
    }
  }
  EXPECT_EQ(muscles, static_cast<int>(source.model.muscles.size()));
}

TEST(OsimExport, WhatCannotBeWrittenIsAnInputErrorNamingIt) {
  const ModelFile source = readModelFile(test::sourcePath(test::kFemaleArm));
  MultibodyModel model = osimExportModel(source.model).model;
  model.muscles[0].path_length_offset_m = 1.0;  // more than its l_SEE0
  EXPECT_TRUE(
      test::containsAll(test::inputErrorOf([&] { osimDocument(model, source.muscles); }),
                        {"muscle '" + model.muscles[0].name + "'", "tendon slack"}));
  const ModelFile fixed_sense = readModelFile(test::sourcePath(test::kFemaleArm));
  EXPECT_TRUE(test::containsAll(
      test::inputErrorOf([&] { osimDocument(fixed_sense.model, fixed_sense.muscles); }),
      {"fixed sense", "quadrant"}));
}

}  // namespace
}  // namespace ehtm
