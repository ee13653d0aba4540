#include "optimise/eps_file.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/json_fields.h"
#include "muscle/muscle_file.h"

namespace ehtm {

namespace {

std::map<std::string, double> readMap(const nlohmann::json& j, const char* key,
                                      const std::string& ctx) {
  const nlohmann::json& m = requireField(j, key, ctx);
  if (!m.is_object()) throw InputError(ctx + ": field '" + key + "' must be an object");
  std::map<std::string, double> out;
  for (const auto& [k, v] : m.items())
    out[k] = numberField(m, k.c_str(), ctx + ": " + key);
  return out;
}

}  // namespace

void writeEpsFile(const EpsFile& eps, const std::string& path) {
  nlohmann::json j;
  j["model"] = eps.model;
  j["criterion"] = eps.criterion;
  j["seed"] = eps.seed;
  j["t1_s"] = eps.t1_s;
  j["gravity"] = eps.gravity;
  j["equilibria"] = nlohmann::json::array();
  for (const EquilibriumPoint& p : eps.equilibria) {
    j["equilibria"].push_back(
        {{"target_deg", p.target_deg},
         {"group_stimulation", p.group_stimulation},
         {"stimulation", p.stimulation},
         {"lambda_m", p.lambda_m},
         {"achieved_angle_deg", p.achieved_angle_deg},
         {"achieved_speed_deg_s", p.achieved_speed_deg_s},
         {"disturbance_displacement_deg", p.disturbance_displacement_deg},
         {"static_stiffness_N_m_per_rad", p.static_stiffness_N_m_per_rad}});
  }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << j.dump(1) << "\n";
}

EpsFile readEpsFile(const std::string& path, const ArmModel& model) {
  const nlohmann::json j = readJsonFile(path);
  checkFields(j, {"model", "criterion", "seed", "t1_s", "gravity", "equilibria"}, path);
  EpsFile eps;
  eps.model = stringField(j, "model", path);
  eps.criterion = stringField(j, "criterion", path);
  eps.seed = static_cast<unsigned>(numberField(j, "seed", path, 0));
  eps.t1_s = numberField(j, "t1_s", path);
  if (j.contains("gravity")) eps.gravity = j["gravity"].get<bool>();
  const nlohmann::json& list = requireField(j, "equilibria", path);
  if (!list.is_array()) throw InputError(path + ": field 'equilibria' must be an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string ctx = path + ": equilibria[" + std::to_string(i) + "]";
    checkFields(list[i],
                {"target_deg", "group_stimulation", "stimulation", "lambda_m",
                 "achieved_angle_deg", "achieved_speed_deg_s",
                 "disturbance_displacement_deg", "static_stiffness_N_m_per_rad"},
                ctx);
    EquilibriumPoint p;
    p.target_deg = numberField(list[i], "target_deg", ctx);
    p.group_stimulation = readMap(list[i], "group_stimulation", ctx);
    p.stimulation = readMap(list[i], "stimulation", ctx);
    p.lambda_m = readMap(list[i], "lambda_m", ctx);
    p.achieved_angle_deg = numberField(list[i], "achieved_angle_deg", ctx, 0);
    p.achieved_speed_deg_s = numberField(list[i], "achieved_speed_deg_s", ctx, 0);
    p.disturbance_displacement_deg =
        numberField(list[i], "disturbance_displacement_deg", ctx, 0);
    p.static_stiffness_N_m_per_rad =
        numberField(list[i], "static_stiffness_N_m_per_rad", ctx, 0);
    for (const auto& [id, v] : p.stimulation) {
      if (model.muscleIndex(id) < 0) {
        throw InputError(ctx + ": stimulation names \"" + id + "\", not a muscle of " +
                         model.name);
      }
      if (!(v >= 0 && v <= 1)) throw outOfRange(ctx + ": stimulation", id, v, "[0, 1]");
    }
    for (const auto& [id, v] : p.lambda_m) {
      if (model.muscleIndex(id) < 0) {
        throw InputError(ctx + ": lambda_m names \"" + id + "\", not a muscle of " +
                         model.name);
      }
      if (!(v > 0)) throw outOfRange(ctx + ": lambda_m", id, v, "(0, inf) m");
    }
    perMuscle(p.stimulation, model, ctx + ": stimulation");
    perMuscle(p.lambda_m, model, ctx + ": lambda_m");
    eps.equilibria.push_back(p);
  }
  return eps;
}

std::vector<double> perMuscle(const std::map<std::string, double>& values,
                              const ArmModel& model, const std::string& context) {
  std::vector<double> out;
  for (const ArmMuscle& m : model.muscles) {
    const auto it = values.find(m.id);
    if (it == values.end())
      throw InputError(context + ": muscle " + m.id + " is missing");
    out.push_back(it->second);
  }
  return out;
}

}  // namespace ehtm
