#include "arm/arm_protocol.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "common/json_fields.h"
#include "muscle/activation_dynamics.h"
#include "muscle/muscle_file.h"

namespace ehtm {

namespace {

PiecewiseLinear curveField(const nlohmann::json& v, const std::string& ctx) {
  if (v.is_number()) return PiecewiseLinear::constant(v.get<double>());
  if (v.is_string()) return PiecewiseLinear::parse(v.get<std::string>(), ctx);
  throw InputError(ctx + " must be a number or a \"t:value,...\" string, got " + v.dump());
}

IntegratorSettings readIntegrator(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j, {"name", "accuracy", "max_step_s", "fixed_step_s"}, ctx);
  IntegratorSettings s;
  if (j.contains("name")) s.kind = integratorFromName(stringField(j, "name", ctx), ctx);
  s.accuracy = numberField(j, "accuracy", ctx, s.accuracy);
  s.max_step_s = numberField(j, "max_step_s", ctx, s.max_step_s);
  s.fixed_step_s = numberField(j, "fixed_step_s", ctx, s.fixed_step_s);
  validate(s, ctx);
  return s;
}

ExternalLoad readLoad(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j, {"type", "schedule", "point_m", "direction"}, ctx);
  ExternalLoad load;
  const std::string type = stringField(j, "type", ctx);
  load.schedule = curveField(requireField(j, "schedule", ctx), ctx + ": field 'schedule'");
  if (type == "elbow_torque") {
    load.kind = ExternalLoad::Kind::kElbowTorque;
  } else if (type == "forearm_force") {
    load.kind = ExternalLoad::Kind::kForearmForce;
    load.point_m = vec3Field(j, "point_m", ctx);
    load.direction = unitVec3Field(j, "direction", ctx);
  } else {
    throw InputError(ctx + ": field 'type' = \"" + type +
                     "\" is not one of elbow_torque, forearm_force");
  }
  return load;
}

}  // namespace

ArmProtocol armProtocolFromJson(const nlohmann::json& j, const ArmModel& model,
                                const std::string& ctx) {
  checkFields(j, {"description", "start_angle_deg", "duration_s", "dt_out_s", "integrator",
                  "hold_until_s", "gravity", "initial_activation", "stimulation", "loads"},
              ctx);
  ArmProtocol p;
  const double start_deg = numberField(j, "start_angle_deg", ctx);
  p.start_angle_rad = start_deg * M_PI / 180.0;
  const ElbowJoint& e = model.elbow;
  if (!(p.start_angle_rad >= e.range_min_rad && p.start_angle_rad <= e.range_max_rad)) {
    throw outOfRange(ctx, "start_angle_deg", start_deg,
                     "[" + formatNumber(e.range_min_rad * 180 / M_PI) + ", " +
                         formatNumber(e.range_max_rad * 180 / M_PI) + "] deg (the elbow's range in " +
                         model.name + ")");
  }
  p.duration_s = numberField(j, "duration_s", ctx);
  if (!(p.duration_s > 0)) throw outOfRange(ctx, "duration_s", p.duration_s, "(0, inf) s");
  p.dt_out_s = numberField(j, "dt_out_s", ctx, 0.001);
  if (!(p.dt_out_s > 0 && p.dt_out_s <= p.duration_s)) {
    throw outOfRange(ctx, "dt_out_s", p.dt_out_s, "(0, duration_s] s");
  }
  if (j.contains("integrator")) p.integrator = readIntegrator(j["integrator"], ctx + ": integrator");
  p.setup.hold_until_s = numberField(j, "hold_until_s", ctx, 0.0);
  if (!(p.setup.hold_until_s >= 0 && p.setup.hold_until_s < p.duration_s)) {
    throw outOfRange(ctx, "hold_until_s", p.setup.hold_until_s, "[0, duration_s) s");
  }
  if (j.contains("gravity")) {
    if (!j["gravity"].is_boolean()) throw InputError(ctx + ": field 'gravity' must be true or false");
    p.setup.gravity = j["gravity"].get<bool>();
  }
  if (j.contains("initial_activation")) {
    const std::string a = stringField(j, "initial_activation", ctx);
    if (a == "rest") {
      p.initial_activation = InitialActivation::kRest;
    } else if (a == "steady") {
      p.initial_activation = InitialActivation::kSteady;
    } else {
      throw InputError(ctx + ": field 'initial_activation' = \"" + a + "\" is not one of rest, steady");
    }
  }
  // Groups first, then single muscles, so that an id overrides its group.
  p.setup.stimulation.assign(model.muscles.size(), PiecewiseLinear::constant(0.0));
  if (j.contains("stimulation")) {
    const nlohmann::json& stim = j["stimulation"];
    if (!stim.is_object()) throw InputError(ctx + ": field 'stimulation' must be an object");
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& [key, value] : stim.items()) {
        const std::string sctx = ctx + ": stimulation." + key;
        const int index = model.muscleIndex(key);
        const std::vector<int> members = model.groupMembers(key);
        if (index < 0 && members.empty()) {
          throw InputError(ctx + ": field 'stimulation' names \"" + key +
                           "\", which is neither a muscle id nor a group of " + model.name);
        }
        const bool is_group = index < 0 || (members.size() > 1);
        if ((pass == 0) != is_group) continue;
        const PiecewiseLinear curve = curveField(value, sctx);
        if (curve.minValue() < 0 || curve.maxValue() > 1) {
          throw InputError(sctx + ": stimulation must lie in the allowed range [0, 1]");
        }
        if (is_group) {
          for (int m : members) p.setup.stimulation[m] = curve;
        } else {
          p.setup.stimulation[index] = curve;
        }
      }
    }
  }
  if (j.contains("loads")) {
    if (!j["loads"].is_array()) throw InputError(ctx + ": field 'loads' must be an array");
    for (std::size_t i = 0; i < j["loads"].size(); ++i) {
      p.setup.loads.push_back(readLoad(j["loads"][i], ctx + ": loads[" + std::to_string(i) + "]"));
    }
  }
  return p;
}

ArmProtocol readArmProtocol(const std::string& path, const ArmModel& model) {
  return armProtocolFromJson(readJsonFile(path), model, path);
}

std::vector<double> initialActivationStates(const ArmModel& model, const ArmProtocol& protocol) {
  std::vector<double> states;
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ActivationParameters& a = model.muscles[i].params.activation;
    states.push_back(protocol.initial_activation == InitialActivation::kSteady
                         ? steadyActivationState(a, protocol.setup.stimulation[i].value(0.0))
                         : restingActivationState(a));
  }
  return states;
}

}  // namespace ehtm
