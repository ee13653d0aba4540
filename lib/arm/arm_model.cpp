#include "arm/arm_model.h"

#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/json_fields.h"
#include "muscle/muscle_file.h"

namespace ehtm {

namespace {

constexpr double kDeg = M_PI / 180.0;

ElbowJoint readElbow(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j,
              {"location_m", "axis", "range_deg", "limit_stiffness_N_m_per_rad",
               "limit_dissipation_s_per_rad", "damping_N_m_s_per_rad"},
              ctx);
  ElbowJoint e;
  e.location_m = vec3Field(j, "location_m", ctx);
  e.axis = unitVec3Field(j, "axis", ctx);
  const nlohmann::json& range = requireField(j, "range_deg", ctx);
  if (!range.is_array() || range.size() != 2 || !range[0].is_number() ||
      !range[1].is_number()) {
    throw InputError(ctx + ": field 'range_deg' must be [min, max] in degrees");
  }
  e.range_min_rad = range[0].get<double>() * kDeg;
  e.range_max_rad = range[1].get<double>() * kDeg;
  if (!(e.range_min_rad < e.range_max_rad) || e.range_min_rad < -M_PI ||
      e.range_max_rad > M_PI) {
    throw InputError(ctx + ": field 'range_deg' = " + range.dump() +
                     " must be increasing and within [-180, 180] deg");
  }
  e.limit_stiffness_N_m_per_rad =
      numberField(j, "limit_stiffness_N_m_per_rad", ctx, 200.0);
  e.limit_dissipation_s_per_rad = numberField(j, "limit_dissipation_s_per_rad", ctx, 1.0);
  e.damping_N_m_s_per_rad = numberField(j, "damping_N_m_s_per_rad", ctx, 0.0);
  if (!(e.limit_stiffness_N_m_per_rad > 0)) {
    throw outOfRange(ctx, "limit_stiffness_N_m_per_rad", e.limit_stiffness_N_m_per_rad,
                     "(0, inf)");
  }
  if (!(e.limit_dissipation_s_per_rad >= 0)) {
    throw outOfRange(ctx, "limit_dissipation_s_per_rad", e.limit_dissipation_s_per_rad,
                     "[0, inf)");
  }
  if (!(e.damping_N_m_s_per_rad >= 0)) {
    throw outOfRange(ctx, "damping_N_m_s_per_rad", e.damping_N_m_s_per_rad, "[0, inf)");
  }
  return e;
}

ForearmSegment readForearm(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j, {"mass_kg", "com_m", "inertia_about_com_kg_m2"}, ctx);
  ForearmSegment f;
  f.mass_kg = numberField(j, "mass_kg", ctx);
  if (!(f.mass_kg > 0)) throw outOfRange(ctx, "mass_kg", f.mass_kg, "(0, inf) kg");
  f.com_m = vec3Field(j, "com_m", ctx);
  const nlohmann::json& I = requireField(j, "inertia_about_com_kg_m2", ctx);
  const std::string ictx = ctx + ": field 'inertia_about_com_kg_m2'";
  if (!I.is_array() || I.size() != 3) throw InputError(ictx + " must be a 3x3 array");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    if (!I[r].is_array() || I[r].size() != 3)
      throw InputError(ictx + " must be a 3x3 array");
    for (int c = 0; c < 3; ++c) {
      if (!I[r][c].is_number()) throw InputError(ictx + " must hold numbers");
      m(r, c) = I[r][c].get<double>();
      f.inertia_about_com_kg_m2[r][c] = m(r, c);
    }
  }
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * m.cwiseAbs().maxCoeff()) {
    throw InputError(ictx + " is not symmetric");
  }
  const Eigen::Vector3d eig =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();
  if (!(eig.minCoeff() > 0)) {
    throw InputError(ictx + " is not positive definite (smallest eigenvalue " +
                     formatNumber(eig.minCoeff()) + " kg m^2)");
  }
  // A rigid body's principal moments obey the triangle inequality.
  if (eig[0] + eig[1] < eig[2] * (1 - 1e-9)) {
    throw InputError(ictx + " violates the triangle inequality of principal moments");
  }
  return f;
}

ArmMuscle readMuscle(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j,
              {"id", "name", "type", "function", "group", "path_length_offset_m",
               "params", "path", "wrap_cylinder"},
              ctx);
  ArmMuscle m;
  if (j.contains("type")) m.type = stringField(j, "type", ctx);
  if (m.type != "ehtm" && m.type != "hill3") {
    throw InputError(ctx + ": field 'type' = \"" + m.type +
                     "\" is not one of ehtm, hill3");
  }
  m.id = stringField(j, "id", ctx);
  m.name = j.contains("name") ? stringField(j, "name", ctx) : m.id;
  const std::string function = stringField(j, "function", ctx);
  if (function == "flexor") {
    m.function = MuscleFunction::kFlexor;
  } else if (function == "extensor") {
    m.function = MuscleFunction::kExtensor;
  } else {
    throw InputError(ctx + ": field 'function' = \"" + function +
                     "\" is not one of flexor, extensor");
  }
  m.group = j.contains("group") ? stringField(j, "group", ctx) : m.id;
  m.path_length_offset_m = numberField(j, "path_length_offset_m", ctx, 0.0);
  m.params = muscleParametersFromJson(requireField(j, "params", ctx), ctx + ": params");
  const nlohmann::json& path = requireField(j, "path", ctx);
  if (!path.is_array() || path.size() < 2) {
    throw InputError(
        ctx +
        ": field 'path' must list at least two points (origin and insertion), got " +
        std::to_string(path.is_array() ? path.size() : 0));
  }
  bool crosses = false;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string pctx = ctx + ": path[" + std::to_string(i) + "]";
    checkFields(path[i], {"body", "p_m", "name"}, pctx);
    PathPoint p;
    const std::string body = stringField(path[i], "body", pctx);
    if (body == "upper_arm") {
      p.body = ArmBody::kUpperArm;
    } else if (body == "forearm") {
      p.body = ArmBody::kForearm;
    } else {
      throw InputError(pctx + ": field 'body' = \"" + body +
                       "\" is not one of upper_arm, forearm");
    }
    p.p_m = vec3Field(path[i], "p_m", pctx);
    p.name = path[i].contains("name") ? stringField(path[i], "name", pctx) : "";
    if (i > 0 && p.body != m.path.back().body) crosses = true;
    m.path.push_back(p);
  }
  if (!crosses)
    throw InputError(ctx +
                     ": field 'path' never crosses the elbow (all points on one body)");
  if (j.contains("wrap_cylinder")) {
    const std::string wctx = ctx + ": wrap_cylinder";
    const nlohmann::json& w = j["wrap_cylinder"];
    checkFields(w, {"center_m", "axis", "radius_m", "sense"}, wctx);
    CylinderSpec c;
    c.center_m = vec3Field(w, "center_m", wctx);
    c.axis = unitVec3Field(w, "axis", wctx);
    c.radius_m = numberField(w, "radius_m", wctx);
    if (!(c.radius_m > 0)) throw outOfRange(wctx, "radius_m", c.radius_m, "(0, inf) m");
    if (w.contains("sense")) c.sense = stringField(w, "sense", wctx);
    if (c.sense != "positive" && c.sense != "negative" && c.sense != "shorter") {
      throw InputError(wctx + ": field 'sense' = \"" + c.sense +
                       "\" is not one of positive, negative, shorter");
    }
    m.wrap_cylinder = c;
  }
  return m;
}

}  // namespace

int ArmModel::muscleIndex(const std::string& id) const {
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    if (muscles[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> ArmModel::groupMembers(const std::string& group) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    if (muscles[i].group == group) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<std::string> ArmModel::groups() const {
  std::vector<std::string> out;
  for (const ArmMuscle& m : muscles) {
    bool seen = false;
    for (const auto& g : out) seen = seen || g == m.group;
    if (!seen) out.push_back(m.group);
  }
  return out;
}

ArmModel readArmModel(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  checkFields(j,
              {"name", "description", "provenance", "gravity_m_s2", "elbow", "forearm",
               "muscles"},
              path);
  ArmModel model;
  model.name = j.contains("name") ? stringField(j, "name", path) : path;
  model.gravity_m_s2 = vec3Field(j, "gravity_m_s2", path);
  model.elbow = readElbow(requireField(j, "elbow", path), path + ": elbow");
  model.forearm = readForearm(requireField(j, "forearm", path), path + ": forearm");
  const nlohmann::json& muscles = requireField(j, "muscles", path);
  if (!muscles.is_array() || muscles.empty()) {
    throw InputError(path + ": field 'muscles' must be a non-empty array");
  }
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    const std::string id = muscles[i].is_object() && muscles[i].contains("id") &&
                                   muscles[i]["id"].is_string()
                               ? " (" + muscles[i]["id"].get<std::string>() + ")"
                               : "";
    ArmMuscle m =
        readMuscle(muscles[i], path + ": muscles[" + std::to_string(i) + "]" + id);
    if (model.muscleIndex(m.id) >= 0) {
      throw InputError(path + ": muscles[" + std::to_string(i) + "]: id '" + m.id +
                       "' appears twice");
    }
    model.muscles.push_back(std::move(m));
  }
  return model;
}

}  // namespace ehtm
