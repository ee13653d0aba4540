#include "model/osim_reader.h"

#include <SimTKcommon.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "common/input_error.h"
#include "common/input_file.h"
#include "common/unit_vector.h"

namespace ehtm {

int MultibodyModel::coordinateIndex(const std::string& name) const {
  for (std::size_t i = 0; i < coordinates.size(); ++i)
    if (coordinates[i].name == name) return static_cast<int>(i);
  return -1;
}

int MultibodyModel::bodyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<int> freeCoordinates(const MultibodyModel& model) {
  std::vector<int> free;
  for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
    bool dependent = false;
    for (const CoordinateCoupler& k : model.couplers) dependent |= k.dependent == int(c);
    if (!model.coordinates[c].locked && !dependent) free.push_back(static_cast<int>(c));
  }
  return free;
}

int MultibodyModel::muscleIndex(const std::string& name) const {
  for (std::size_t i = 0; i < muscles.size(); ++i)
    if (muscles[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

using Element = SimTK::Xml::Element;

/// One step of where an element sits: its tag, with its name if it has one.
std::string describe(const Element& e) {
  const std::string name = e.getOptionalAttributeValue("name");
  return e.getElementTag() + (name.empty() ? "" : " '" + name + "'");
}

class Reader {
 public:
  explicit Reader(std::string context) : context_(std::move(context)) {}

  OsimModel read(Element root);

 private:
  // --- errors and values --------------------------------------------------
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(context_ + ": " + where + ": " + what);
  }
  std::string at(const std::string& where, const Element& e) const {
    return where + "/" + describe(e);
  }
  std::vector<double> numbers(const Element& e, const std::string& where) const;
  double number(const Element& parent, const std::string& tag, const std::string& where,
                const double* fallback = nullptr) const;
  Vec3 vec3(const Element& parent, const std::string& tag, const std::string& where,
            const Vec3* fallback = nullptr) const;
  bool flag(const Element& parent, const std::string& tag, const std::string& where,
            bool fallback) const;
  std::string text(const Element& parent, const std::string& tag) const;
  void ignore(const std::string& what) { ignored_[what] += 1; }

  // --- parts ---------------------------------------------------------------
  CoordinateFunction function(const Element& holder, const std::string& where) const;
  std::string bodyOfPath(const std::string& path, const std::string& where) const;
  int coordinateOfPath(const std::string& path, const std::string& where) const;
  void readBody(const Element& e, const std::string& where);
  void readWrapObjects(const Element& body, const std::string& body_name,
                       const std::string& where);
  Joint jointHead(const Element& e, const std::string& where) const;
  void finishJoint(const Element& e, Joint j, const char* coordinate_set,
                   const std::string& where);
  void readJoint4(const Element& e, const std::string& where);
  void readJoint3(const Element& e, const std::string& child_body,
                  const std::string& where);
  void readCoordinates(const Element& set, Joint& joint, const std::string& where);
  void independentAxes(Joint& joint, const std::string& where);
  void readTransform(const Element& spatial, Joint& joint, const std::string& where);
  void readConstraint(const Element& e, const std::string& where);
  void readForce(const Element& e, const std::string& where);
  ModelPathPoint readPathPoint(const Element& e, const std::string& where) const;

  std::string context_;
  bool v4_{true};
  MultibodyModel model_;
  std::map<std::string, int> ignored_;
  std::set<int> typed_;  ///< coordinates whose file says their motion type (3.x)
  std::vector<std::string> adjusted_;
  /// Constraints and forces are read after the joints, whose coordinates they name.
  std::vector<std::pair<Element, std::string>> constraints_, forces_;
};

std::vector<double> Reader::numbers(const Element& e, const std::string& where) const {
  const std::string s = e.getValue();
  std::vector<double> out;
  const char* p = s.c_str();
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);  // overflow gives inf (underflow is fine)
    if (end == p || !std::isfinite(v))
      fail(where + "/" + e.getElementTag(),
           "'" + s + "' is not a list of finite numbers");
    out.push_back(v);
    p = end;
    if (out.size() > 100000)
      fail(where + "/" + e.getElementTag(), "more than 100000 numbers");
  }
  return out;
}

double Reader::number(const Element& parent, const std::string& tag,
                      const std::string& where, const double* fallback) const {
  Element e = const_cast<Element&>(parent).getOptionalElement(tag);
  if (!e.isValid()) {
    if (fallback) return *fallback;
    fail(where, "has no <" + tag + ">");
  }
  const std::vector<double> v = numbers(e, where);
  if (v.size() != 1) fail(where + "/" + tag, "'" + e.getValue() + "' is not one number");
  return v[0];
}

Vec3 Reader::vec3(const Element& parent, const std::string& tag, const std::string& where,
                  const Vec3* fallback) const {
  Element e = const_cast<Element&>(parent).getOptionalElement(tag);
  if (!e.isValid()) {
    if (fallback) return *fallback;
    fail(where, "has no <" + tag + ">");
  }
  const std::vector<double> v = numbers(e, where);
  if (v.size() != 3)
    fail(where + "/" + tag, "'" + e.getValue() + "' is not three numbers");
  return {v[0], v[1], v[2]};
}

bool Reader::flag(const Element& parent, const std::string& tag, const std::string& where,
                  bool fallback) const {
  const std::string v = text(parent, tag);
  if (v.empty()) return fallback;
  if (v == "true" || v == "1") return true;
  if (v == "false" || v == "0") return false;
  fail(where + "/" + tag, "'" + v + "' is not true or false");
}

std::string Reader::text(const Element& parent, const std::string& tag) const {
  Element e = const_cast<Element&>(parent).getOptionalElement(tag);
  if (!e.isValid()) return "";
  std::string v = e.getValue();
  const auto b = v.find_first_not_of(" \t\r\n"), l = v.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : v.substr(b, l - b + 1);
}

// A function inside `holder`: its one child of a function's tag, or a
// <function> element holding one (3.x, and MultiplierFunction).
CoordinateFunction Reader::function(const Element& holder,
                                    const std::string& where) const {
  for (Element e : const_cast<Element&>(holder).getAllElements()) {
    const std::string tag = e.getElementTag();
    const std::string w = at(where, e);
    if (tag == "function") return function(e, w);
    if (tag == "Constant") return CoordinateFunction::constant(number(e, "value", w));
    if (tag == "LinearFunction") {
      Element c = e.getOptionalElement("coefficients");
      if (!c.isValid()) fail(w, "has no <coefficients>");
      const std::vector<double> k = numbers(c, w);
      if (k.size() != 2)
        fail(w + "/coefficients", "needs two numbers (slope, intercept)");
      return CoordinateFunction::linear(k[0], k[1]);
    }
    if (tag == "SimmSpline" || tag == "NaturalCubicSpline" ||
        tag == "PiecewiseLinearFunction") {
      Element xe = e.getOptionalElement("x"), ye = e.getOptionalElement("y");
      if (!xe.isValid() || !ye.isValid()) fail(w, "needs <x> and <y>");
      std::vector<double> x = numbers(xe, w), y = numbers(ye, w);
      if (x.size() != y.size()) fail(w, "<x> and <y> differ in length");
      if (tag == "SimmSpline")
        return CoordinateFunction::simmSpline(x, y, context_ + ": " + w);
      if (tag == "NaturalCubicSpline")
        return CoordinateFunction::naturalCubicSpline(x, y, context_ + ": " + w);
      return CoordinateFunction::piecewiseLinear(x, y, context_ + ": " + w);
    }
    if (tag == "MultiplierFunction") {
      const double one = 1.0;
      return CoordinateFunction::multiplier(function(e, w), number(e, "scale", w, &one));
    }
    if (tag == "scale" || tag == "coordinates" || tag == "axis") continue;
    fail(w, "the function " + tag +
                " is not supported (Constant, LinearFunction, "
                "PiecewiseLinearFunction, NaturalCubicSpline, SimmSpline, "
                "MultiplierFunction)");
  }
  fail(where, "holds no function");
}

// "/bodyset/r_humerus", "/ground", "r_humerus" (3.x), "../ground": the body.
std::string Reader::bodyOfPath(const std::string& path, const std::string& where) const {
  std::string name = path;
  const auto slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  if (name == kGroundBody || model_.bodyIndex(name) >= 0) return name;
  fail(where, "'" + path +
                  "' names no body of the model (a frame on another frame is not "
                  "supported)");
}

int Reader::coordinateOfPath(const std::string& path, const std::string& where) const {
  std::string name = path;
  const auto slash = name.find_last_of('/');
  if (slash != std::string::npos) name = name.substr(slash + 1);
  const int i = model_.coordinateIndex(name);
  if (i < 0) fail(where, "'" + path + "' names no coordinate of the model");
  return i;
}

void Reader::readBody(const Element& e, const std::string& where) {
  Body b;
  b.name = e.getOptionalAttributeValue("name");
  if (b.name.empty()) fail(where, "a Body without a name");
  if (b.name == kGroundBody) return;  // 3.x: ground is a body of the set
  if (model_.bodyIndex(b.name) >= 0) fail(where, "a second body named '" + b.name + "'");
  const double zero = 0.0;
  b.mass_kg = number(e, "mass", where);
  if (b.mass_kg < 0) fail(where + "/mass", "is negative");
  const Vec3 origin{0, 0, 0};
  b.com_m = vec3(e, "mass_center", where, &origin);
  Element inertia = const_cast<Element&>(e).getOptionalElement("inertia");
  if (inertia.isValid()) {
    const std::vector<double> v = numbers(inertia, where);
    if (v.size() != 6) fail(where + "/inertia", "needs six numbers (xx yy zz xy xz yz)");
    for (int k = 0; k < 6; ++k) b.inertia_kg_m2[k] = v[k];
  } else {
    const char* tags[] = {"inertia_xx", "inertia_yy", "inertia_zz",
                          "inertia_xy", "inertia_xz", "inertia_yz"};
    for (int k = 0; k < 6; ++k) b.inertia_kg_m2[k] = number(e, tags[k], where, &zero);
  }
  auto& I = b.inertia_kg_m2;
  for (int k = 0; k < 3; ++k)
    if (I[k] < 0) fail(where + "/inertia", "a moment of inertia is negative");
  const double largest = std::max({I[0], I[1], I[2]});
  const bool physical = I[0] + I[1] >= I[2] && I[0] + I[2] >= I[1] && I[1] + I[2] >= I[0];
  if (!physical) {
    if (I[3] != 0 || I[4] != 0 || I[5] != 0)
      fail(where + "/inertia", "its moments break the triangle inequality");
    const std::string before =
        formatNumber(I[0]) + " " + formatNumber(I[1]) + " " + formatNumber(I[2]);
    for (int k = 0; k < 3; ++k)
      I[k] = I[k] == largest ? I[k] : std::max(I[k], largest / 2);
    adjusted_.push_back(where + "/inertia: " + before +
                        " kg m^2 breaks the triangle "
                        "inequality; used " +
                        formatNumber(I[0]) + " " + formatNumber(I[1]) + " " +
                        formatNumber(I[2]));
  }
  model_.bodies.push_back(b);
}

void Reader::readWrapObjects(const Element& body, const std::string& body_name,
                             const std::string& where) {
  Element set = const_cast<Element&>(body).getOptionalElement("WrapObjectSet");
  if (!set.isValid()) return;
  Element objects = set.getOptionalElement("objects");
  if (!objects.isValid()) return;
  for (Element e : objects.getAllElements()) {
    const std::string tag = e.getElementTag(), w = at(where + "/WrapObjectSet", e);
    WrapObject o;
    o.name = e.getOptionalAttributeValue("name");
    if (!osimWrapTags().contains(tag))
      fail(w, "the wrap object " + tag + " is not supported (" + osimWrapTags().list() +
                  ")");
    o.kind = osimWrapTags().parse(tag, w, "tag");
    if (o.kind == WrapKind::kEllipsoid) {
      o.dimensions_m = vec3(e, "dimensions", w);
    } else {
      o.radius_m = number(e, "radius", w);
      if (o.kind == WrapKind::kCylinder) o.length_m = number(e, "length", w);
    }
    const bool bad =
        o.kind == WrapKind::kEllipsoid
            ? !(o.dimensions_m[0] > 0 && o.dimensions_m[1] > 0 && o.dimensions_m[2] > 0)
            : !(o.radius_m > 0) || (o.kind == WrapKind::kCylinder && o.length_m < 0);
    if (bad) fail(w, "its radius, length or dimensions must be positive");
    const Vec3 zero{0, 0, 0};
    o.frame.body = body_name;
    o.frame.translation_m = vec3(e, "translation", w, &zero);
    o.frame.orientation_rad = vec3(e, "xyz_body_rotation", w, &zero);
    o.active = flag(e, "active", w, true);
    const std::string q = text(e, "quadrant");
    static const std::map<std::string, WrapQuadrant> quadrants{
        {"", WrapQuadrant::kAll},      {"all", WrapQuadrant::kAll},
        {"+x", WrapQuadrant::kPlusX},  {"x", WrapQuadrant::kPlusX},
        {"-x", WrapQuadrant::kMinusX}, {"+y", WrapQuadrant::kPlusY},
        {"y", WrapQuadrant::kPlusY},   {"-y", WrapQuadrant::kMinusY},
        {"+z", WrapQuadrant::kPlusZ},  {"z", WrapQuadrant::kPlusZ},
        {"-z", WrapQuadrant::kMinusZ}};
    const auto it = quadrants.find(q);
    if (it == quadrants.end())
      fail(w + "/quadrant", "'" + q + "' is not one of all, +x, -x, +y, -y, +z, -z");
    o.quadrant = it->second;
    for (const WrapObject& other : model_.wrap_objects)
      if (other.name == o.name) fail(w, "a second wrap object named '" + o.name + "'");
    model_.wrap_objects.push_back(o);
  }
}

void Reader::readCoordinates(const Element& set, Joint& joint, const std::string& where) {
  Element objects = const_cast<Element&>(set).getOptionalElement("objects");
  Element list = objects.isValid() ? objects : set;
  for (Element e : list.getAllElements("Coordinate")) {
    const std::string w = at(where, e);
    Coordinate c;
    c.name = e.getOptionalAttributeValue("name");
    if (c.name.empty()) fail(w, "a Coordinate without a name");
    if (model_.coordinateIndex(c.name) >= 0)
      fail(w, "a second coordinate named '" + c.name + "'");
    const double zero = 0.0;
    c.default_value = number(e, "default_value", w, &zero);
    Element range = e.getOptionalElement("range");
    if (range.isValid()) {
      const std::vector<double> r = numbers(range, w);
      if (r.size() != 2 || !(r[0] <= r[1]))
        fail(w + "/range", "needs two numbers, min <= max");
      c.range_min = r[0];
      c.range_max = r[1];
    } else {
      c.range_min = -1e3;
      c.range_max = 1e3;
    }
    c.locked = flag(e, "locked", w, false);
    c.clamped = flag(e, "clamped", w, false);
    const std::string motion = text(e, "motion_type");
    if (motion == "translational")
      c.kind = CoordinateKind::kTranslational;
    else if (!motion.empty() && motion != "rotational")
      fail(w + "/motion_type",
           "'" + motion + "' is neither rotational nor translational");
    if (!motion.empty()) typed_.insert(static_cast<int>(model_.coordinates.size()));
    joint.coordinates.push_back(static_cast<int>(model_.coordinates.size()));
    model_.coordinates.push_back(c);
  }
}

void Reader::readTransform(const Element& spatial, Joint& joint,
                           const std::string& where) {
  static const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                                 "translation1", "translation2", "translation3"};
  const Vec3 axes[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::set<std::string> seen;
  for (Element e : const_cast<Element&>(spatial).getAllElements("TransformAxis")) {
    const std::string name = e.getOptionalAttributeValue("name"), w = at(where, e);
    int k = -1;
    for (int i = 0; i < 6; ++i)
      if (name == names[i]) k = i;
    if (k < 0 || !seen.insert(name).second)
      fail(w, "a TransformAxis must be one of rotation1..3, translation1..3, once each");
    TransformAxis& a = joint.transform[k];
    a.axis = vec3(e, "axis", w, &axes[k]);
    if (!normaliseDirection(a.axis)) fail(w + "/axis", "is the zero vector");
    const std::string coords = text(e, "coordinates");
    if (coords.find_first_of(" \t\n") != std::string::npos)
      fail(w + "/coordinates", "'" + coords +
                                   "': a function of more than one coordinate is "
                                   "not supported");
    if (!coords.empty()) {
      const int c = model_.coordinateIndex(coords);
      if (c < 0)
        fail(w + "/coordinates", "'" + coords + "' is no coordinate of the joint");
      a.coordinate = c;
    }
    a.function = function(e, w);
  }
  independentAxes(joint, where);
  // A coordinate that turns an axis is rotational, even where translations
  // follow it too (a knee's); one that only moves the joint is translational.
  for (int c : joint.coordinates) {
    if (typed_.count(c)) continue;
    bool rotates = false, translates = false;
    for (int k = 0; k < 6; ++k)
      if (joint.transform[k].coordinate == c) (k < 3 ? rotates : translates) = true;
    if (translates && !rotates)
      model_.coordinates[c].kind = CoordinateKind::kTranslational;
  }
}

// Simbody's general mobilizer needs the three rotation axes, and the three
// translation axes, pairwise independent. An axis that moves nothing (no
// coordinate, a constant 0) may point anywhere: one parallel to another is
// turned to x, y or z, as OpenSim does, and said so; two that move are an
// input error.
void Reader::independentAxes(Joint& joint, const std::string& where) {
  static const char* names[6] = {"rotation1",    "rotation2",    "rotation3",
                                 "translation1", "translation2", "translation3"};
  const auto parallel = [](const Vec3& a, const Vec3& b) {
    const Vec3 c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                 a[0] * b[1] - a[1] * b[0]};
    return std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) <= 1e-5;
  };
  for (int first : {0, 3}) {
    std::vector<int> kept;
    std::vector<int> idle;
    for (int k = first; k < first + 3; ++k) {
      const TransformAxis& a = joint.transform[k];
      const bool moves = a.coordinate ||
                         a.function.kind() != CoordinateFunction::Kind::kConstant ||
                         a.function.value(0.0) != 0.0;
      (moves ? kept : idle).push_back(k);
    }
    for (std::size_t i = 0; i < kept.size(); ++i)
      for (std::size_t j = i + 1; j < kept.size(); ++j)
        if (parallel(joint.transform[kept[i]].axis, joint.transform[kept[j]].axis))
          fail(
              where + "/SpatialTransform",
              std::string(names[kept[i]]) + " and " + names[kept[j]] +
                  " have parallel axes: a joint's rotation (or translation) axes must be "
                  "independent");
    for (int k : idle) {
      const auto clashes = [&](const Vec3& v) {
        for (int o : kept)
          if (parallel(v, joint.transform[o].axis)) return true;
        return false;
      };
      Vec3& axis = joint.transform[k].axis;
      if (clashes(axis)) {
        for (const Vec3 v : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
          if (clashes(v)) continue;
          adjusted_.push_back(where + "/SpatialTransform/" + names[k] +
                              ": its axis, parallel to another and moving nothing, "
                              "turned to " +
                              formatNumber(v[0]) + " " + formatNumber(v[1]) + " " +
                              formatNumber(v[2]));
          axis = v;
          break;
        }
      }
      kept.push_back(k);
    }
  }
}

// A joint's name and kind, from its tag.
Joint Reader::jointHead(const Element& e, const std::string& where) const {
  const std::string tag = e.getElementTag();
  if (!osimJointTags().contains(tag))
    fail(where,
         "the joint " + tag + " is not supported (" + osimJointTags().list() + ")");
  Joint j;
  j.name = e.getOptionalAttributeValue("name");
  j.kind = osimJointTags().parse(tag, where, "tag");
  return j;
}

// Its coordinates (in the element `coordinate_set`), their number, and a
// custom joint's transform; then the joint joins the model.
void Reader::finishJoint(const Element& e, Joint j, const char* coordinate_set,
                         const std::string& where) {
  if (Element cs = const_cast<Element&>(e).getOptionalElement(coordinate_set);
      cs.isValid())
    readCoordinates(cs, j, where + "/" + coordinate_set);
  if (j.kind == JointKind::kWeld && !j.coordinates.empty())
    fail(where, "a WeldJoint has no coordinates");
  if (j.kind == JointKind::kPin && j.coordinates.size() != 1)
    fail(where, "a PinJoint has exactly one coordinate");
  if (j.kind == JointKind::kCustom) {
    Element st = const_cast<Element&>(e).getOptionalElement("SpatialTransform");
    if (!st.isValid()) fail(where, "a CustomJoint without a SpatialTransform");
    readTransform(st, j, where + "/SpatialTransform");
  }
  model_.joints.push_back(std::move(j));
}

// 4.x: frames in the joint, named by its sockets.
void Reader::readJoint4(const Element& e, const std::string& where) {
  Joint j = jointHead(e, where);
  std::map<std::string, BodyFrame> frames;
  if (Element fs = const_cast<Element&>(e).getOptionalElement("frames"); fs.isValid()) {
    for (Element f : fs.getAllElements()) {
      const std::string fw = at(where + "/frames", f);
      if (f.getElementTag() != "PhysicalOffsetFrame")
        fail(fw, "a joint's frame must be a PhysicalOffsetFrame");
      BodyFrame bf;
      bf.body = bodyOfPath(text(f, "socket_parent"), fw + "/socket_parent");
      const Vec3 zero{0, 0, 0};
      bf.translation_m = vec3(f, "translation", fw, &zero);
      bf.orientation_rad = vec3(f, "orientation", fw, &zero);
      frames[f.getOptionalAttributeValue("name")] = bf;
    }
  }
  const auto frame = [&](const char* socket) {
    const std::string path = text(e, socket);
    if (path.empty()) fail(where, std::string("has no <") + socket + ">");
    std::string name = path;
    const auto slash = name.find_last_of('/');
    if (slash != std::string::npos) name = name.substr(slash + 1);
    if (const auto it = frames.find(name); it != frames.end()) return it->second;
    BodyFrame bf;
    bf.body = bodyOfPath(path, where + "/" + socket);
    return bf;
  };
  j.parent = frame("socket_parent_frame");
  j.child = frame("socket_child_frame");
  finishJoint(e, std::move(j), "coordinates", where);
}

// 3.x: <Joint><CustomJoint> inside the child body, with parent_body and the
// frames' locations and orientations as fields.
void Reader::readJoint3(const Element& e, const std::string& child_body,
                        const std::string& where) {
  Joint j = jointHead(e, where);
  const Vec3 zero{0, 0, 0};
  j.parent.body = bodyOfPath(text(e, "parent_body"), where + "/parent_body");
  j.parent.translation_m = vec3(e, "location_in_parent", where, &zero);
  j.parent.orientation_rad = vec3(e, "orientation_in_parent", where, &zero);
  j.child.body = child_body;
  j.child.translation_m = vec3(e, "location", where, &zero);
  j.child.orientation_rad = vec3(e, "orientation", where, &zero);
  finishJoint(e, std::move(j), "CoordinateSet", where);
}

void Reader::readConstraint(const Element& e, const std::string& where) {
  const std::string tag = e.getElementTag();
  if (tag != "CoordinateCouplerConstraint")
    fail(where,
         "the constraint " + tag + " is not supported (CoordinateCouplerConstraint)");
  if (!flag(e, "isEnforced", where, true) || flag(e, "isDisabled", where, false)) {
    ignore("CoordinateCouplerConstraint, not enforced");
    return;
  }
  CoordinateCoupler c;
  c.name = e.getOptionalAttributeValue("name");
  const std::string independent = text(e, "independent_coordinate_names");
  if (independent.find_first_of(" \t\n") != std::string::npos || independent.empty())
    fail(where + "/independent_coordinate_names", "needs exactly one coordinate");
  c.independent = coordinateOfPath(independent, where + "/independent_coordinate_names");
  c.dependent = coordinateOfPath(text(e, "dependent_coordinate_name"),
                                 where + "/dependent_coordinate_name");
  Element f = const_cast<Element&>(e).getOptionalElement("coupled_coordinates_function");
  if (!f.isValid()) fail(where, "has no <coupled_coordinates_function>");
  const double one = 1.0;
  c.function =
      CoordinateFunction::multiplier(function(f, where + "/coupled_coordinates_function"),
                                     number(e, "scale_factor", where, &one));
  model_.couplers.push_back(std::move(c));
}

ModelPathPoint Reader::readPathPoint(const Element& e, const std::string& where) const {
  const std::string tag = e.getElementTag();
  ModelPathPoint p;
  p.name = e.getOptionalAttributeValue("name");
  const std::string frame = v4_ ? text(e, "socket_parent_frame") : text(e, "body");
  if (frame.empty()) fail(where, v4_ ? "has no <socket_parent_frame>" : "has no <body>");
  p.body = bodyOfPath(frame, where);
  if (tag == "PathPoint") {
    p.kind = PathPointKind::kFixed;
    p.location_m = vec3(e, "location", where);
  } else if (tag == "ConditionalPathPoint") {
    p.kind = PathPointKind::kConditional;
    p.location_m = vec3(e, "location", where);
    p.coordinate = coordinateOfPath(
        v4_ ? text(e, "socket_coordinate") : text(e, "coordinate"), where);
    Element range = const_cast<Element&>(e).getOptionalElement("range");
    if (!range.isValid()) fail(where, "has no <range>");
    const std::vector<double> r = numbers(range, where);
    if (r.size() != 2 || !(r[0] <= r[1]))
      fail(where + "/range", "needs two numbers, min <= max");
    p.range_min = r[0];
    p.range_max = r[1];
  } else if (tag == "MovingPathPoint") {
    p.kind = PathPointKind::kMoving;
    const char* loc[3] = {"x_location", "y_location", "z_location"};
    const char* sock4[3] = {"socket_x_coordinate", "socket_y_coordinate",
                            "socket_z_coordinate"};
    const char* sock3[3] = {"x_coordinate", "y_coordinate", "z_coordinate"};
    for (int k = 0; k < 3; ++k) {
      Element f = const_cast<Element&>(e).getOptionalElement(loc[k]);
      if (!f.isValid()) fail(where, std::string("has no <") + loc[k] + ">");
      p.moving[k] = function(f, where + "/" + loc[k]);
      p.moving_coordinates[k] =
          coordinateOfPath(text(e, v4_ ? sock4[k] : sock3[k]), where + "/" + loc[k]);
    }
  } else {
    fail(where,
         "the path point " + tag +
             " is not supported (PathPoint, ConditionalPathPoint, MovingPathPoint)");
  }
  return p;
}

void Reader::readForce(const Element& e, const std::string& where) {
  const std::string tag = e.getElementTag();
  static const std::set<std::string> contact{
      "HuntCrossleyForce", "ElasticFoundationForce", "SmoothSphereHalfSpaceForce"};
  if (contact.count(tag)) fail(where, "contact forces are not supported");
  const bool muscle_fields =
      const_cast<Element&>(e).getOptionalElement("max_isometric_force").isValid() &&
      const_cast<Element&>(e).getOptionalElement("optimal_fiber_length").isValid() &&
      const_cast<Element&>(e).getOptionalElement("tendon_slack_length").isValid() &&
      const_cast<Element&>(e).getOptionalElement("pennation_angle_at_optimal").isValid();
  if (!muscle_fields)
    fail(where,
         "the force " + tag +
             " is not supported (a muscle with max_isometric_force, "
             "optimal_fiber_length, tendon_slack_length and pennation_angle_at_optimal)");
  if (!flag(e, "appliesForce", where, true) || flag(e, "isDisabled", where, false)) {
    ignore(tag + ", not applying its force");
    return;
  }
  ModelMuscle m;
  m.name = e.getOptionalAttributeValue("name");
  if (m.name.empty()) fail(where, "a muscle without a name");
  for (const ModelMuscle& other : model_.muscles)
    if (other.name == m.name) fail(where, "a second muscle named '" + m.name + "'");
  m.source.class_name = tag;
  m.F_max_N = number(e, "max_isometric_force", where);
  m.l_CEopt_m = number(e, "optimal_fiber_length", where);
  m.l_SEE0_m = number(e, "tendon_slack_length", where);
  m.source.pennation_at_optimal_rad = number(e, "pennation_angle_at_optimal", where);
  if (!(m.F_max_N > 0)) fail(where + "/max_isometric_force", "must be positive");
  if (!(m.l_CEopt_m > 0)) fail(where + "/optimal_fiber_length", "must be positive");
  if (!(m.l_SEE0_m > 0)) fail(where + "/tendon_slack_length", "must be positive");
  Element path = const_cast<Element&>(e).getOptionalElement("GeometryPath");
  if (!path.isValid()) fail(where, "has no GeometryPath");
  const std::string pw = at(where, path);
  Element points = path.getOptionalElement("PathPointSet");
  Element objects = points.isValid() ? points.getOptionalElement("objects") : Element();
  if (!objects.isValid()) fail(pw, "has no PathPointSet/objects");
  for (Element p : objects.getAllElements())
    m.points.push_back(readPathPoint(p, at(pw + "/PathPointSet", p)));
  if (m.points.size() < 2) fail(pw, "a path needs at least two points");
  if (Element wraps = path.getOptionalElement("PathWrapSet"); wraps.isValid()) {
    if (Element wo = wraps.getOptionalElement("objects"); wo.isValid()) {
      for (Element w : wo.getAllElements("PathWrap")) {
        const std::string ww = at(pw + "/PathWrapSet", w);
        PathWrap pwrap;
        const std::string object = text(w, "wrap_object");
        pwrap.wrap_object = -1;
        for (std::size_t i = 0; i < model_.wrap_objects.size(); ++i)
          if (model_.wrap_objects[i].name == object)
            pwrap.wrap_object = static_cast<int>(i);
        if (pwrap.wrap_object < 0)
          fail(ww + "/wrap_object", "'" + object + "' names no wrap object of the model");
        if (Element r = w.getOptionalElement("range"); r.isValid()) {
          const std::vector<double> v = numbers(r, ww);
          if (v.size() != 2) fail(ww + "/range", "needs two numbers");
          pwrap.range_begin = static_cast<int>(v[0]);
          pwrap.range_end = static_cast<int>(v[1]);
        }
        m.wraps.push_back(pwrap);
      }
    }
  }
  model_.muscles.push_back(std::move(m));
}

OsimModel Reader::read(Element root) {
  if (root.getElementTag() != "OpenSimDocument")
    fail(root.getElementTag(), "the root element must be OpenSimDocument");
  const std::string version = root.getOptionalAttributeValue("Version");
  v4_ = !version.empty() && std::atol(version.c_str()) >= 40000;
  Element m = root.getOptionalElement("Model");
  if (!m.isValid()) fail("OpenSimDocument", "has no Model");
  const std::string where = "Model";
  model_.name = m.getOptionalAttributeValue("name");
  model_.source = context_;
  const std::string length = text(m, "length_units"), force = text(m, "force_units");
  if (!length.empty() && length != "meters" && length != "m")
    fail(where + "/length_units", "'" + length + "': only meters are supported");
  if (!force.empty() && force != "N" && force != "newtons")
    fail(where + "/force_units", "'" + force + "': only N is supported");
  const Vec3 standard{0, -9.80665, 0};
  model_.gravity_m_s2 = vec3(m, "gravity", where, &standard);

  // Bodies first (joints and paths name them), then their wrap objects and
  // (3.x) their joints, in the order of the file.
  Element bodyset = m.getOptionalElement("BodySet");
  Element bodies = bodyset.isValid() ? bodyset.getOptionalElement("objects") : Element();
  std::vector<Element> body_elements;
  if (bodies.isValid()) {
    for (Element b : bodies.getAllElements()) {
      const std::string w = at(where + "/BodySet", b);
      if (b.getElementTag() != "Body") fail(w, "a BodySet holds Body elements");
      readBody(b, w);
      body_elements.push_back(b);
    }
  }
  // 4.x: the ground is a frame of its own, which may carry wrap objects.
  if (Element ground = m.getOptionalElement("Ground"); v4_ && ground.isValid())
    readWrapObjects(ground, kGroundBody, where + "/Ground");
  for (Element b : body_elements) {
    const std::string name = b.getOptionalAttributeValue("name"),
                      w = at(where + "/BodySet", b);
    readWrapObjects(b, name, w);
    if (!v4_ && name != kGroundBody) {
      Element holder = b.getOptionalElement("Joint");
      if (!holder.isValid()) fail(w, "has no <Joint>");
      for (Element j : holder.getAllElements()) readJoint3(j, name, at(w + "/Joint", j));
    }
  }
  for (Element child : m.getAllElements()) {
    const std::string tag = child.getElementTag(), w = at(where, child);
    Element objects = child.getOptionalElement("objects");
    const int count =
        objects.isValid() ? static_cast<int>(objects.getAllElements().size()) : 0;
    if (tag == "BodySet" || tag == "gravity" || tag == "length_units" ||
        tag == "force_units") {
      continue;
    } else if (tag == "JointSet") {
      if (objects.isValid())
        for (Element j : objects.getAllElements()) readJoint4(j, at(w, j));
    } else if (tag == "ConstraintSet" || tag == "ForceSet") {
      if (objects.isValid())
        for (Element c : objects.getAllElements())
          (tag == "ForceSet" ? forces_ : constraints_).push_back({c, at(w, c)});
    } else if (tag == "ComponentSet" || tag == "components") {
      if (count > 0 || (tag == "components" && !child.getAllElements().empty()))
        fail(w, "components are not supported");
    } else if (count > 0) {
      ignore(tag + " (" + std::to_string(count) + " objects)");
    } else if (tag == "Ground" || tag == "credits" || tag == "publications" ||
               tag == "defaults" || tag == "assembly_accuracy" || tag == "MarkerSet" ||
               tag == "ContactGeometrySet" || tag == "ControllerSet" ||
               tag == "ProbeSet" || tag == "WrapObjectSet" || tag == "frames") {
      continue;  // empty, or without effect on the dynamics
    } else {
      ignore(tag);
    }
  }
  for (const auto& [c, w] : constraints_) readConstraint(c, w);
  for (const auto& [f, w] : forces_) readForce(f, w);
  for (const Joint& j : model_.joints)
    if (j.child.body == kGroundBody)
      fail("Model/" + j.name, "a joint's child is the ground");

  OsimModel out;
  out.model = std::move(model_);
  out.adjusted = adjusted_;
  for (const auto& [what, n] : ignored_)
    out.ignored.push_back(n == 1 ? what : what + " x" + std::to_string(n));
  return out;
}

}  // namespace

const EnumNames<JointKind>& osimJointTags() {
  static const EnumNames<JointKind> tags{{"WeldJoint", JointKind::kWeld},
                                         {"PinJoint", JointKind::kPin},
                                         {"CustomJoint", JointKind::kCustom}};
  return tags;
}

const EnumNames<WrapKind>& osimWrapTags() {
  static const EnumNames<WrapKind> tags{{"WrapCylinder", WrapKind::kCylinder},
                                        {"WrapSphere", WrapKind::kSphere},
                                        {"WrapEllipsoid", WrapKind::kEllipsoid}};
  return tags;
}

OsimModel parseOsim(const std::string& text, const std::string& context) {
  SimTK::Xml::Document doc;
  try {
    doc.readFromString(text);
  } catch (const std::exception& e) {
    throw InputError(context + ": not a readable XML document: " + e.what());
  }
  try {
    return Reader(context).read(doc.getRootElement());
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // SimTK::Xml's own (a malformed element)
    throw InputError(context + ": " + e.what());
  }
}

OsimModel readOsim(const std::string& path) {
  return parseOsim(readInputFile(path), path);
}

}  // namespace ehtm
