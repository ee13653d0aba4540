#include "arm/arm_protocol.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include <map>

#include "arm/run_fields.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/units.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {

namespace {

using nlohmann::json;

const EnumNames<ExternalLoad::Kind>& loadKindNames() {
  static const EnumNames<ExternalLoad::Kind> names{
      {"elbow_torque", ExternalLoad::Kind::kElbowTorque},
      {"forearm_force", ExternalLoad::Kind::kForearmForce}};
  return names;
}

const FieldTable<ExternalLoad>& loadTable() {
  using L = ExternalLoad;
  static const FieldTable<L> table = [] {
    FieldTable<L> t("Protocol: load", "One entry of a protocol's `loads`.");
    t.choice("type", &L::kind, loadKindNames(),
             "a torque about the elbow (+ flexion), or a force at a forearm point")
        .required();
    // Physical bounds: a torque or force beyond them is no load on an arm.
    t.schedule("schedule", &L::schedule, "N m or N", Range::from(-1e4, 1e4),
               "the load over time")
        .required();
    t.vec3("point_m", &L::point_m, "m",
           "forearm_force: point of application, forearm frame", false, 10.0);
    t.vec3("direction", &L::direction, "-",
           "forearm_force: direction, upper-arm frame (normalised)", true);
    return t;
  }();
  return table;
}

// The file as written: muscles named by id or group, resolved for a model below.
struct ProtocolFile {
  ArmProtocol protocol;
  std::map<std::string, PiecewiseLinear> stimulation;
  std::map<std::string, ControllerParameters> controllers;
};

// An object whose values are read by `read_one` (context "<ctx>: <field>.<key>").
template <class V, class ReadOne>
FieldTable<ProtocolFile>::Field namedMap(const char* name, const char* type,
                                         std::map<std::string, V> ProtocolFile::*member,
                                         const char* doc, ReadOne read_one) {
  auto f = FieldTable<ProtocolFile>::describe(
      name, type, "-", "keys: muscle ids or groups of the model", "{}", doc);
  f.read = [=](const json& v, ProtocolFile& p, const std::string& ctx) {
    if (!v.is_object()) throw wrongType(ctx, name, "an object", v);
    for (const auto& [key, value] : v.items()) {
      (p.*member).insert_or_assign(key, read_one(value, ctx + ": " + name + "." + key));
    }
  };
  return f;
}

const FieldTable<ProtocolFile>& protocolTable() {
  using F = ProtocolFile;
  static const FieldTable<F> table = [] {
    FieldTable<F> t("Protocol",
                    "The protocol of `ehtm simulate` (experiments/examples/*.json).");
    t.note("description", "string", "free text");
    t.number(
         "start_angle_deg", [](F& f) -> double& { return f.protocol.start_angle_rad; },
         "deg", Range::any(), "elbow flexion at t = 0, inside the model's range",
         kRadPerDeg)
        .required();
    addRunTimeFields(
        t, [](F& f) -> double& { return f.protocol.duration_s; },
        [](F& f) -> double& { return f.protocol.dt_out_s; },
        [](F& f) -> IntegratorSettings& { return f.protocol.integrator; });
    t.number(
        "hold_until_s", [](F& f) -> double& { return f.protocol.setup.hold_until_s; },
        "s", Range::nonNegative(),
        "the elbow is locked until then (settling), below duration_s");
    addRunStartFields(
        t, [](F& f) -> bool& { return f.protocol.setup.gravity; },
        [](F& f) -> InitialActivation& { return f.protocol.initial_activation; });
    t.custom(namedMap(
        "stimulation", "object of schedules", &F::stimulation,
        "open-loop (alpha) STIM in [0, 1] per muscle or group; others get 0; "
        "an id overrides its group",
        [](const json& v, const std::string& ctx) {
          PiecewiseLinear c = jsonSchedule(v, ctx, "stimulation");
          if (!(c.minValue() >= 0 && c.maxValue() <= 1)) {
            throw outOfRange(ctx, "stimulation",
                             c.minValue() < 0 ? c.minValue() : c.maxValue(), "[0, 1]");
          }
          return c;
        }));
    t.custom(
        namedMap("controllers", "object of controllers", &F::controllers,
                 "a controller per muscle or group (see Controller); a muscle may not "
                 "appear in both stimulation and controllers",
                 [](const json& v, const std::string& ctx) {
                   ControllerParameters c = controllerTable().read(v, ctx);
                   if (c.type != ControllerType::kAlpha &&
                       c.type != ControllerType::kReflex && !v.contains("lambda_m")) {
                     throw InputError(ctx + ": required field 'lambda_m' is missing");
                   }
                   return c;
                 }));
    auto loads = FieldTable<F>::describe("loads", "array of objects", "-",
                                         "see Protocol: load", "[]", "external loads");
    loads.read = [](const json& v, F& f, const std::string& ctx) {
      if (!v.is_array()) throw wrongType(ctx, "loads", "an array", v);
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string lctx = ctx + ": loads[" + std::to_string(i) + "]";
        const ExternalLoad load = loadTable().read(v[i], lctx);
        if (load.kind == ExternalLoad::Kind::kForearmForce) {
          for (const char* key : {"point_m", "direction"}) {
            if (!v[i].contains(key)) {
              throw InputError(lctx + ": required field '" + std::string(key) +
                               "' is missing (forearm_force)");
            }
          }
        }
        f.protocol.setup.loads.push_back(load);
      }
    };
    t.custom(loads);
    return t;
  }();
  return table;
}

// Calls f(muscle index, value, context) for each entry of `named`, whose keys
// are muscle ids or groups: groups first, then single muscles, so that an id
// overrides its group.
template <class V, class F>
void forEachNamedMuscle(const std::map<std::string, V>& named, const char* field,
                        const ArmModel& model, const std::string& ctx, F f) {
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& [key, value] : named) {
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

const EnumNames<InitialActivation>& initialActivationNames() {
  static const EnumNames<InitialActivation> names{{"rest", InitialActivation::kRest},
                                                  {"steady", InitialActivation::kSteady}};
  return names;
}

std::string armProtocolFormatMarkdown() {
  return protocolTable().markdown() + "\n" + loadTable().markdown();
}

ArmProtocol armProtocolFromJson(const json& j, const ArmModel& model,
                                const std::string& ctx) {
  const ProtocolFile file = protocolTable().read(j, ctx);
  ArmProtocol p = file.protocol;
  const ElbowJoint& e = model.elbow;
  if (!(p.start_angle_rad >= e.range_min_rad && p.start_angle_rad <= e.range_max_rad)) {
    throw outOfRange(ctx, "start_angle_deg", p.start_angle_rad * kDegPerRad,
                     "[" + formatNumber(e.range_min_rad * kDegPerRad) + ", " +
                         formatNumber(e.range_max_rad * kDegPerRad) +
                         "] deg (the elbow's range in " + model.name + ")");
  }
  if (!(p.dt_out_s <= p.duration_s)) {
    throw outOfRange(ctx, "dt_out_s", p.dt_out_s, "(0, duration_s] s");
  }
  if (!(p.setup.hold_until_s < p.duration_s)) {
    throw outOfRange(ctx, "hold_until_s", p.setup.hold_until_s, "[0, duration_s) s");
  }
  validate(p.integrator, ctx + ": integrator");
  p.setup.controllers.assign(model.muscles.size(), ControllerParameters{});
  std::vector<bool> stimulated(model.muscles.size(), false);
  forEachNamedMuscle(file.stimulation, "stimulation", model, ctx,
                     [&](int m, const PiecewiseLinear& v, const std::string&) {
                       p.setup.controllers[m].stim_open = v;
                       stimulated[m] = true;
                     });
  forEachNamedMuscle(file.controllers, "controllers", model, ctx,
                     [&](int m, const ControllerParameters& c, const std::string& sctx) {
                       if (stimulated[m]) {
                         throw InputError(sctx + ": muscle " + model.muscles[m].id +
                                          " has both a 'stimulation' and a 'controllers' "
                                          "entry");
                       }
                       p.setup.controllers[m] = c;
                     });
  for (std::size_t m = 0; m < model.muscles.size(); ++m) {
    validate(p.setup.controllers[m], ctx + ": muscle " + model.muscles[m].id);
  }
  return p;
}

ArmProtocol readArmProtocol(const std::string& path, const ArmModel& model) {
  return armProtocolFromJson(readJsonFile(path), model, path);
}

double initialActivationState(const ActivationParameters& a,
                              const ControllerParameters& c, InitialActivation initial) {
  return initial == InitialActivation::kSteady
             ? steadyActivationState(
                   a, clamp01(c.stim_open.value(0.0) + c.external.value(0.0)))
             : restingActivationState(a);
}

std::vector<double> initialActivationStates(const ArmModel& model,
                                            const ArmProtocol& protocol) {
  std::vector<double> states;
  for (std::size_t i = 0; i < model.muscles.size(); ++i)
    states.push_back(initialActivationState(model.muscles[i].params.activation,
                                            protocol.setup.controllers[i],
                                            protocol.initial_activation));
  return states;
}

}  // namespace ehtm
