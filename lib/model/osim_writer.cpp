#include "model/osim_writer.h"

#include <SimTKcommon.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/output_file.h"
#include "model/model_muscles.h"
#include "muscle/muscle_file.h"

namespace ehtm {

namespace {

using SimTK::Xml::Element;

// A cylinder the elbow format leaves infinite: long enough that every
// tangent point of the arm lies on it.
inline constexpr double kLongCylinder_m = 10.0;

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string numbers(const double* x, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? " " : "") + number(x[i]);
  return s;
}

Element add(Element& parent, const std::string& tag, const std::string& value = "") {
  Element e(tag, value);
  parent.appendNode(e);
  return e;
}

Element named(Element& parent, const std::string& tag, const std::string& name) {
  Element e = add(parent, tag);
  e.setAttributeValue("name", name);
  return e;
}

// A body's path in the document (OpenSim 4's sockets).
std::string bodyPath(const std::string& body) {
  return body == kGroundBody ? "/ground" : "/bodyset/" + body;
}

void writeWrapSet(Element& frame, const MultibodyModel& model, const std::string& body);

void writeFrame(Element& frames, const std::string& name, const BodyFrame& f) {
  Element e = named(frames, "PhysicalOffsetFrame", name);
  add(e, "socket_parent", bodyPath(f.body));
  add(e, "translation", numbers(f.translation_m.data(), 3));
  add(e, "orientation", numbers(f.orientation_rad.data(), 3));
}

void writeCoordinate(Element& coordinates, const Coordinate& c) {
  Element e = named(coordinates, "Coordinate", c.name);
  add(e, "default_value", number(c.default_value));
  add(e, "default_speed_value", "0");
  const double range[2]{c.range_min, c.range_max};
  add(e, "range", numbers(range, 2));
  add(e, "clamped", c.clamped ? "true" : "false");
  add(e, "locked", c.locked ? "true" : "false");
}

void writeWrap(Element& set, const WrapObject& w) {
  if (w.kind != WrapKind::kCylinder)
    throw InputError("export osim: wrap object '" + w.name +
                     "': only cylinders are written (the elbow format's)");
  if (w.sense != WrapSense::kShorter)
    throw InputError("export osim: cylinder '" + w.name +
                     "' wraps in a fixed sense, which OpenSim lacks: give it the "
                     "quadrant that keeps it (multibody/osim_export.h)");
  Element e = named(set, "WrapCylinder", w.name);
  add(e, "active", w.active ? "true" : "false");
  add(e, "xyz_body_rotation", numbers(w.frame.orientation_rad.data(), 3));
  add(e, "translation", numbers(w.frame.translation_m.data(), 3));
  add(e, "quadrant", osimQuadrantName(w));
  add(e, "radius", number(w.radius_m));
  add(e, "length", number(std::isfinite(w.length_m) ? w.length_m : kLongCylinder_m));
}

void writeWrapSet(Element& frame, const MultibodyModel& model, const std::string& body) {
  Element set = named(frame, "WrapObjectSet", "wrapobjectset");
  Element objects = add(set, "objects");
  for (const WrapObject& w : model.wrap_objects)
    if (w.frame.body == body) writeWrap(objects, w);
}

void writeBody(Element& objects, const MultibodyModel& model, const Body& b) {
  Element e = named(objects, "Body", b.name);
  writeWrapSet(e, model, b.name);
  add(e, "mass", number(b.mass_kg));
  add(e, "mass_center", numbers(b.com_m.data(), 3));
  add(e, "inertia", numbers(b.inertia_kg_m2.data(), 6));
}

}  // namespace

std::string osimQuadrantName(const WrapObject& w) {
  switch (w.quadrant) {
    case WrapQuadrant::kPlusX:
      return "+x";
    case WrapQuadrant::kMinusX:
      return "-x";
    case WrapQuadrant::kPlusY:
      return "+y";
    case WrapQuadrant::kMinusY:
      return "-y";
    case WrapQuadrant::kPlusZ:
      return "+z";
    case WrapQuadrant::kMinusZ:
      return "-z";
    case WrapQuadrant::kAll:
      break;
  }
  return "all";
}

std::string osimDocument(const MultibodyModel& model,
                         const std::vector<MuscleParameters>& muscles) {
  SimTK::Xml::Document doc;
  doc.setRootTag("OpenSimDocument");
  Element root = doc.getRootElement();
  root.setAttributeValue("Version", "40000");
  Element m = named(root, "Model", model.name);
  Element ground = named(m, "Ground", "ground");
  writeWrapSet(ground, model, kGroundBody);
  add(m, "gravity", numbers(model.gravity_m_s2.data(), 3));
  add(m, "credits",
      "Exported by ehtm-arm from " + model.source +
          ". The EHTM's parameters and path-length offsets are in the .ehtm.json "
          "file beside this one.");
  add(m, "length_units", "meters");
  add(m, "force_units", "N");

  Element bodyset = named(m, "BodySet", "bodyset");
  Element bodies = add(bodyset, "objects");
  for (const Body& b : model.bodies) writeBody(bodies, model, b);

  Element jointset = named(m, "JointSet", "jointset");
  Element joints = add(jointset, "objects");
  for (const Joint& j : model.joints) {
    if (j.kind == JointKind::kCustom)
      throw InputError("export osim: joint '" + j.name +
                       "': only weld and pin joints are written (the elbow format's)");
    Element e =
        named(joints, j.kind == JointKind::kPin ? "PinJoint" : "WeldJoint", j.name);
    add(e, "socket_parent_frame", j.name + "_parent");
    add(e, "socket_child_frame", j.name + "_child");
    if (!j.coordinates.empty()) {
      Element coordinates = add(e, "coordinates");
      for (int c : j.coordinates)
        writeCoordinate(coordinates, model.coordinates[static_cast<std::size_t>(c)]);
    }
    Element frames = add(e, "frames");
    writeFrame(frames, j.name + "_parent", j.parent);
    writeFrame(frames, j.name + "_child", j.child);
  }

  Element forceset = named(m, "ForceSet", "forceset");
  Element forces = add(forceset, "objects");
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ModelMuscle& mu = model.muscles[i];
    const MuscleParameters& p = muscles.at(i);
    const double slack = p.l_SEE0 - mu.path_length_offset_m;
    if (!(slack > 0))
      throw InputError("export osim: muscle '" + mu.name + "': l_SEE0 " +
                       number(p.l_SEE0) + " m minus its path-length offset " +
                       number(mu.path_length_offset_m) +
                       " m is not a positive tendon slack length");
    Element e = named(forces, "Millard2012EquilibriumMuscle", mu.name);
    add(e, "appliesForce", "true");
    Element path = named(e, "GeometryPath", "geometrypath");
    Element points = add(path, "PathPointSet");
    Element po = add(points, "objects");
    for (const ModelPathPoint& pt : mu.points) {
      if (pt.kind != PathPointKind::kFixed)
        throw InputError("export osim: muscle '" + mu.name + "', point '" + pt.name +
                         "': only fixed path points are written (the elbow format's)");
      Element x = named(po, "PathPoint", pt.name);
      add(x, "socket_parent_frame", bodyPath(pt.body));
      add(x, "location", numbers(pt.location_m.data(), 3));
    }
    if (!mu.wraps.empty()) {
      Element wraps = add(path, "PathWrapSet");
      Element wo = add(wraps, "objects");
      for (std::size_t k = 0; k < mu.wraps.size(); ++k) {
        const PathWrap& w = mu.wraps[k];
        Element x = named(wo, "PathWrap", mu.name + "-wrap" + std::to_string(k + 1));
        add(x, "wrap_object",
            model.wrap_objects[static_cast<std::size_t>(w.wrap_object)].name);
        add(x, "method", "hybrid");
        const double range[2]{double(w.range_begin), double(w.range_end)};
        add(x, "range", numbers(range, 2));
      }
    }
    add(e, "max_isometric_force", number(p.F_max));
    add(e, "optimal_fiber_length", number(p.l_CEopt));
    add(e, "tendon_slack_length", number(slack));
    add(e, "pennation_angle_at_optimal", "0");
  }
  SimTK::String text;
  doc.setIndentString("\t");
  doc.writeToString(text);
  return text;
}

nlohmann::json osimOverrides(const MultibodyModel& model,
                             const std::vector<MuscleParameters>& muscles) {
  nlohmann::json own = nlohmann::json::object(), paths = nlohmann::json::object();
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    own[model.muscles[i].name] = muscleParametersToJson(muscles.at(i));
    paths[model.muscles[i].name] = {
        {"path_length_offset_m", model.muscles[i].path_length_offset_m}};
  }
  return {{"description", "The EHTM side of " + model.name +
                              " (exported by ehtm-arm from " + model.source + ")"},
          {"muscles", own},
          {"paths", paths}};
}

void writeOsimModel(const MultibodyModel& model,
                    const std::vector<MuscleParameters>& muscles,
                    const std::string& path) {
  const std::string overrides = muscleOverridesPath(path);
  const std::string text = osimDocument(model, muscles);
  checkWritable(overrides);
  writeTextFile(path, text);
  writeTextFile(overrides, osimOverrides(model, muscles).dump(1) + "\n");
}

}  // namespace ehtm
