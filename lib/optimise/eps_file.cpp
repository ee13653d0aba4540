#include "optimise/eps_file.h"

#include <nlohmann/json.hpp>

#include "common/field_table.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "common/units.h"
#include "optimise/model_equilibrium.h"

namespace ehtm {

namespace {

const FieldTable<EquilibriumPoint>& pointTable() {
  using P = EquilibriumPoint;
  static const FieldTable<P> table = [] {
    FieldTable<P> t("Equilibrium file: equilibrium", "One entry of `equilibria`.");
    t.number("target_deg", &P::target_deg, "deg", Range::from(-180, 180),
             "the elbow angle it holds, inside the model's range (an elbow's file)")
        .defaultText("required for an elbow");
    t.numberMap("posture_deg", &P::posture_deg, "deg or m", Range::any(),
                "the posture it holds (a read model's file): every free coordinate "
                "by name, degrees for a rotation, metres for a translation")
        .defaultText("required for a model");
    t.numberMap("group_stimulation", &P::group_stimulation, "-", Range::unitClosed(),
                "STIM per optimisation group");
    t.numberMap("stimulation", &P::stimulation, "-", Range::unitClosed(),
                "STIM per muscle id, every muscle of the model")
        .required();
    t.numberMap("lambda_m", &P::lambda_m, "m", Range::positive(),
                "lambda target (equilibrium fibre length, Eq. 14) per muscle id")
        .required();
    t.number("achieved_angle_deg", &P::achieved_angle_deg, "deg", Range::any(),
             "simulated angle at t1")
        .number("achieved_speed_deg_s", &P::achieved_speed_deg_s, "deg/s", Range::any(),
                "simulated speed at t1 (a model's: the fastest free coordinate's)")
        .numberMap("achieved_posture_deg", &P::achieved_posture_deg, "deg or m",
                   Range::any(), "a model's: each free coordinate at t1")
        .number("disturbance_displacement_deg", &P::disturbance_displacement_deg, "deg",
                Range::any(),
                "displacement under the disturbance after t1 (Eq. 13; a model's: the "
                "largest over the free coordinates, each pushed by the disturbance)")
        .number("static_stiffness_N_m_per_rad", &P::static_stiffness_N_m_per_rad,
                "N m/rad", Range::any(),
                "-d torque / d angle at rest (a model's: the smallest eigenvalue of "
                "the symmetric part of -dF/dq)");
    return t;
  }();
  return table;
}

const FieldTable<EquilibriumSet>& epsTable() {
  static const FieldTable<EquilibriumSet> table = [] {
    FieldTable<EquilibriumSet> t(
        "Equilibrium file",
        "Written by `ehtm optimise` and `ehtm transfer` (eps.json); read "
        "back by the Kistemaker study and `ehtm transfer`.");
    t.string("model", &EquilibriumSet::model, "the arm model's name").required();
    t.string("criterion", &EquilibriumSet::criterion, "stiffness, effort or transfer")
        .required();
    t.integer("seed", &EquilibriumSet::seed, Range::from(0, 4294967295.0),
              "seed of the optimisation's random starts");
    t.number("t1_s", &EquilibriumSet::t1_s, "s", Range::positive(),
             "time at which the posture was checked (Eqs. 10, 11)")
        .required();
    t.boolean("gravity", &EquilibriumSet::gravity,
              "whether the equilibria hold under gravity");
    t.number("eps_angle_deg", &EquilibriumSet::eps_angle_deg, "deg or m",
             Range::positive(),
             "a model's file: the tolerance of Eq. 10 it was verified to")
        .defaultText("-");
    t.number("eps_speed_deg_s", &EquilibriumSet::eps_speed_deg_s, "deg/s or m/s",
             Range::positive(),
             "a model's file: the tolerance of Eq. 11 it was verified to")
        .defaultText("-");
    t.objects("equilibria", &EquilibriumSet::equilibria, pointTable(), "the equilibria",
              1)
        .required();
    return t;
  }();
  return table;
}

}  // namespace

std::string epsFormatMarkdown() {
  return epsTable().markdown() + "\n" + pointTable().markdown();
}

nlohmann::json epsToJson(const EquilibriumSet& eps) {
  nlohmann::json j = epsTable().write(eps);
  // Each form writes its own fields only (an elbow's files stay as they were).
  const bool postures = eps.postures();
  if (!postures || !std::isfinite(eps.eps_angle_deg)) j.erase("eps_angle_deg");
  if (!postures || !std::isfinite(eps.eps_speed_deg_s)) j.erase("eps_speed_deg_s");
  const std::vector<std::string> elbow{"target_deg", "achieved_angle_deg"},
      model{"posture_deg", "achieved_posture_deg"};
  for (nlohmann::json& p : j["equilibria"]) {
    for (const std::string& field : postures ? elbow : model) p.erase(field);
    if (postures && p["group_stimulation"].empty()) p.erase("group_stimulation");
  }
  return j;
}

void writeEpsFile(const EquilibriumSet& eps, const std::string& path) {
  writeTextFile(path, epsToJson(eps).dump(1) + "\n");
}

EquilibriumSet epsFromJson(const nlohmann::json& j, const ArmModel& model,
                           const std::string& path) {
  const EquilibriumSet eps = epsTable().read(j, path);
  for (std::size_t i = 0; i < eps.equilibria.size(); ++i) {
    const EquilibriumPoint& p = eps.equilibria[i];
    const std::string ctx = path + ": equilibria[" + std::to_string(i) + "]";
    if (!j["equilibria"][i].contains("target_deg"))
      throw InputError(ctx + ": required field 'target_deg' is missing" +
                       (p.posture_deg.empty()
                            ? std::string()
                            : " (this is a read model's file of postures; " + model.name +
                                  " is an elbow)"));
    const double lo = model.elbow.range_min_rad * kDegPerRad;
    const double hi = model.elbow.range_max_rad * kDegPerRad;
    if (!(p.target_deg >= lo && p.target_deg <= hi)) {
      throw outOfRange(ctx, "target_deg", p.target_deg,
                       "[" + formatNumber(lo) + ", " + formatNumber(hi) +
                           "] deg (the elbow's range in " + model.name + ")");
    }
    for (const auto& [field, values] :
         {std::pair{"stimulation", &p.stimulation}, {"lambda_m", &p.lambda_m}}) {
      for (const auto& item : *values) {
        if (model.muscleIndex(item.first) < 0) {
          throw InputError(ctx + ": " + field + " names \"" + item.first +
                           "\", not a muscle of " + model.name);
        }
      }
      perMuscle(*values, model, ctx + ": " + field);
    }
  }
  return eps;
}

EquilibriumSet readEpsFile(const std::string& path, const ArmModel& model) {
  return epsFromJson(readJsonFile(path), model, path);
}

EquilibriumSet epsFromJson(const nlohmann::json& j, const MultibodyModel& model,
                           const std::string& path) {
  const EquilibriumSet eps = epsTable().read(j, path);
  for (std::size_t i = 0; i < eps.equilibria.size(); ++i) {
    const EquilibriumPoint& p = eps.equilibria[i];
    const std::string ctx = path + ": equilibria[" + std::to_string(i) + "]";
    if (p.posture_deg.empty())
      throw InputError(ctx + ": required field 'posture_deg' is missing (" +
                       model.source + " is a model of postures)");
    modelPosture(model, p.posture_deg, ctx + ": posture_deg");
    for (const auto& [field, values] :
         {std::pair{"stimulation", &p.stimulation}, {"lambda_m", &p.lambda_m}}) {
      for (const auto& item : *values)
        if (model.muscleIndex(item.first) < 0)
          throw InputError(ctx + ": " + field + " names \"" + item.first +
                           "\", not a muscle of " + model.source);
      for (const ModelMuscle& m : model.muscles)
        if (!values->count(m.name))
          throw InputError(ctx + ": " + field + ": muscle " + m.name + " is missing");
    }
  }
  return eps;
}

EquilibriumSet readEpsFile(const std::string& path, const MultibodyModel& model) {
  return epsFromJson(readJsonFile(path), model, path);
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
