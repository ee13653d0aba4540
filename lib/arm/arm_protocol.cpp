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
  throw InputError(ctx + " must be a number or a \"t:value,...\" string, got " +
                   v.dump());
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
  load.schedule =
      curveField(requireField(j, "schedule", ctx), ctx + ": field 'schedule'");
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

ControllerParameters readController(const nlohmann::json& j, const std::string& ctx) {
  checkFields(j,
              {"type", "stim_open", "lambda_m", "kp", "kd_s", "delay_s",
               "feedback_only_when_stretched", "omega", "t_contr_s", "tau_s",
               "reflex_hold_while_stretched", "external"},
              ctx);
  ControllerParameters c;
  const std::string type = stringField(j, "type", ctx);
  bool known = false;
  for (ControllerType t : {ControllerType::kAlpha, ControllerType::kLambda,
                           ControllerType::kHybridKistemaker,
                           ControllerType::kHybridStandard, ControllerType::kReflex}) {
    if (type == controllerTypeName(t)) c.type = t, known = true;
  }
  if (!known) {
    throw InputError(
        ctx + ": field 'type' = \"" + type +
        "\" is not one of alpha, lambda, hybrid_kistemaker, hybrid_standard, reflex");
  }
  if (j.contains("stim_open"))
    c.stim_open = curveField(j["stim_open"], ctx + ": field 'stim_open'");
  if (j.contains("lambda_m"))
    c.lambda_m = curveField(j["lambda_m"], ctx + ": field 'lambda_m'");
  if (j.contains("external"))
    c.external = curveField(j["external"], ctx + ": field 'external'");
  c.kp = numberField(j, "kp", ctx, c.kp);
  c.kd_s = numberField(j, "kd_s", ctx, c.kd_s);
  c.delay_s = numberField(j, "delay_s", ctx, c.delay_s);
  c.omega = numberField(j, "omega", ctx, c.omega);
  c.t_contr_s = numberField(j, "t_contr_s", ctx, c.t_contr_s);
  c.tau_s = numberField(j, "tau_s", ctx, c.tau_s);
  for (const auto& [key, member] :
       {std::pair{"feedback_only_when_stretched",
                  &ControllerParameters::feedback_only_when_stretched},
        std::pair{"reflex_hold_while_stretched",
                  &ControllerParameters::reflex_hold_while_stretched}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_boolean())
      throw InputError(ctx + ": field '" + key + "' must be true or false");
    c.*member = j[key].get<bool>();
  }
  if (c.type == ControllerType::kLambda || c.type == ControllerType::kHybridKistemaker ||
      c.type == ControllerType::kHybridStandard) {
    if (!j.contains("lambda_m"))
      throw InputError(ctx + ": required field 'lambda_m' is missing");
  }
  return c;
}

// Calls f(muscle index, value, context) for each entry of object `field`,
// whose keys are muscle ids or groups: groups first, then single muscles, so
// that an id overrides its group.
template <class F>
void forEachNamedMuscle(const nlohmann::json& j, const char* field, const ArmModel& model,
                        const std::string& ctx, F f) {
  if (!j.contains(field)) return;
  const nlohmann::json& entries = j[field];
  if (!entries.is_object())
    throw InputError(ctx + ": field '" + field + "' must be an object");
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& [key, value] : entries.items()) {
      const std::string sctx = ctx + ": " + field + "." + key;
      const int index = model.muscleIndex(key);
      const std::vector<int> members = model.groupMembers(key);
      if (index < 0 && members.empty()) {
        throw InputError(ctx + ": field '" + field + "' names \"" + key +
                         "\", which is neither a muscle id nor a group of " + model.name);
      }
      const bool is_group = index < 0 || members.size() > 1;
      if ((pass == 0) != is_group) continue;
      if (is_group) {
        for (int m : members) f(m, value, sctx);
      } else {
        f(index, value, sctx);
      }
    }
  }
}

}  // namespace

ArmProtocol armProtocolFromJson(const nlohmann::json& j, const ArmModel& model,
                                const std::string& ctx) {
  checkFields(j,
              {"description", "start_angle_deg", "duration_s", "dt_out_s", "integrator",
               "hold_until_s", "gravity", "initial_activation", "stimulation",
               "controllers", "loads"},
              ctx);
  ArmProtocol p;
  const double start_deg = numberField(j, "start_angle_deg", ctx);
  p.start_angle_rad = start_deg * M_PI / 180.0;
  const ElbowJoint& e = model.elbow;
  if (!(p.start_angle_rad >= e.range_min_rad && p.start_angle_rad <= e.range_max_rad)) {
    throw outOfRange(ctx, "start_angle_deg", start_deg,
                     "[" + formatNumber(e.range_min_rad * 180 / M_PI) + ", " +
                         formatNumber(e.range_max_rad * 180 / M_PI) +
                         "] deg (the elbow's range in " + model.name + ")");
  }
  p.duration_s = numberField(j, "duration_s", ctx);
  if (!(p.duration_s > 0))
    throw outOfRange(ctx, "duration_s", p.duration_s, "(0, inf) s");
  p.dt_out_s = numberField(j, "dt_out_s", ctx, 0.001);
  if (!(p.dt_out_s > 0 && p.dt_out_s <= p.duration_s)) {
    throw outOfRange(ctx, "dt_out_s", p.dt_out_s, "(0, duration_s] s");
  }
  if (j.contains("integrator"))
    p.integrator = readIntegrator(j["integrator"], ctx + ": integrator");
  p.setup.hold_until_s = numberField(j, "hold_until_s", ctx, 0.0);
  if (!(p.setup.hold_until_s >= 0 && p.setup.hold_until_s < p.duration_s)) {
    throw outOfRange(ctx, "hold_until_s", p.setup.hold_until_s, "[0, duration_s) s");
  }
  if (j.contains("gravity")) {
    if (!j["gravity"].is_boolean())
      throw InputError(ctx + ": field 'gravity' must be true or false");
    p.setup.gravity = j["gravity"].get<bool>();
  }
  if (j.contains("initial_activation")) {
    const std::string a = stringField(j, "initial_activation", ctx);
    if (a == "rest") {
      p.initial_activation = InitialActivation::kRest;
    } else if (a == "steady") {
      p.initial_activation = InitialActivation::kSteady;
    } else {
      throw InputError(ctx + ": field 'initial_activation' = \"" + a +
                       "\" is not one of rest, steady");
    }
  }
  p.setup.controllers.assign(model.muscles.size(), ControllerParameters{});
  std::vector<std::string> assigned_by(model.muscles.size());
  forEachNamedMuscle(j, "stimulation", model, ctx,
                     [&](int m, const nlohmann::json& v, const std::string& sctx) {
                       p.setup.controllers[m].stim_open = curveField(v, sctx);
                       assigned_by[m] = "stimulation";
                     });
  forEachNamedMuscle(
      j, "controllers", model, ctx,
      [&](int m, const nlohmann::json& v, const std::string& sctx) {
        if (assigned_by[m] == "stimulation") {
          throw InputError(sctx + ": muscle " + model.muscles[m].id +
                           " has both a 'stimulation' and a 'controllers' entry");
        }
        p.setup.controllers[m] = readController(v, sctx);
      });
  for (std::size_t m = 0; m < model.muscles.size(); ++m) {
    validate(p.setup.controllers[m], ctx + ": muscle " + model.muscles[m].id);
  }
  if (j.contains("loads")) {
    if (!j["loads"].is_array())
      throw InputError(ctx + ": field 'loads' must be an array");
    for (std::size_t i = 0; i < j["loads"].size(); ++i) {
      p.setup.loads.push_back(
          readLoad(j["loads"][i], ctx + ": loads[" + std::to_string(i) + "]"));
    }
  }
  return p;
}

ArmProtocol readArmProtocol(const std::string& path, const ArmModel& model) {
  return armProtocolFromJson(readJsonFile(path), model, path);
}

std::vector<double> initialActivationStates(const ArmModel& model,
                                            const ArmProtocol& protocol) {
  std::vector<double> states;
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ActivationParameters& a = model.muscles[i].params.activation;
    const ControllerParameters& c = protocol.setup.controllers[i];
    states.push_back(protocol.initial_activation == InitialActivation::kSteady
                         ? steadyActivationState(
                               a, clamp01(c.stim_open.value(0.0) + c.external.value(0.0)))
                         : restingActivationState(a));
  }
  return states;
}

}  // namespace ehtm
