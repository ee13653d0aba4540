#include "multibody/model_protocol.h"

#include <map>
#include <nlohmann/json.hpp>

#include "arm/run_fields.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/units.h"

namespace ehtm {

namespace {

using nlohmann::json;

// A load as written: the coordinate by name, resolved for a model below.
struct LoadFile {
  std::string coordinate;
  PiecewiseLinear schedule = PiecewiseLinear::constant(0.0);
};

const FieldTable<LoadFile>& loadTable() {
  static const FieldTable<LoadFile> table = [] {
    FieldTable<LoadFile> t("Model protocol: load",
                           "A generalized force on one coordinate of the model.");
    t.string("coordinate", &LoadFile::coordinate, "the coordinate's name in the model")
        .required();
    t.schedule("schedule", &LoadFile::schedule, "N m or N", Range::from(-1e4, 1e4),
               "the load over time: a torque on a rotation, a force on a translation")
        .required();
    return t;
  }();
  return table;
}

// The file as written: coordinates and muscles by name.
struct ProtocolFile {
  ModelProtocol protocol;
  std::map<std::string, double> start_posture;
  std::map<std::string, json> stimulation, controllers;
  std::vector<LoadFile> loads;
};

FieldTable<ProtocolFile>::Field byMuscle(
    const char* name, const char* type, std::map<std::string, json> ProtocolFile::*member,
    const char* doc) {
  auto f = FieldTable<ProtocolFile>::describe(
      name, type, "-", "keys: muscle names of the model, or \"all\"", "{}", doc);
  f.read = [=](const json& v, ProtocolFile& p, const std::string& ctx) {
    if (!v.is_object()) throw wrongType(ctx, name, "an object", v);
    for (const auto& [key, value] : v.items()) (p.*member)[key] = value;
  };
  return f;
}

const FieldTable<ProtocolFile>& protocolTable() {
  using F = ProtocolFile;
  static const FieldTable<F> table = [] {
    FieldTable<F> t("Model protocol",
                    "The protocol of `ehtm simulate --model MODEL.osim` "
                    "(experiments/arm26/*.json).");
    t.note("description", "string", "free text");
    t.numberMap("start_posture_deg", &F::start_posture, "deg or m", Range::any(),
                "each coordinate's value at t = 0 by name (degrees for rotations, "
                "metres for translations), inside its range; others start at their "
                "default");
    addRunTimeFields(
        t, [](F& f) -> double& { return f.protocol.duration_s; },
        [](F& f) -> double& { return f.protocol.dt_out_s; },
        [](F& f) -> IntegratorSettings& { return f.protocol.integrator; });
    addRunStartFields(
        t, [](F& f) -> bool& { return f.protocol.gravity; },
        [](F& f) -> InitialActivation& { return f.protocol.initial_activation; });
    t.custom(byMuscle("stimulation", "object of schedules", &F::stimulation,
                      "open-loop (alpha) STIM in [0, 1] per muscle; others get 0; a "
                      "muscle's own entry (here or in controllers) overrides \"all\""));
    t.custom(byMuscle("controllers", "object of controllers", &F::controllers,
                      "a controller per muscle (see Controller); a muscle may not "
                      "be named in both stimulation and controllers"));
    t.objects("loads", &F::loads, loadTable(), "generalized forces on coordinates");
    return t;
  }();
  return table;
}

int coordinateIndex(const MultibodyModel& model, const std::string& name,
                    const std::string& ctx, const char* field) {
  const int c = model.coordinateIndex(name);
  if (c < 0)
    throw InputError(ctx + ": field '" + field + "' names \"" + name +
                     "\", which is not a coordinate of " + model.source);
  return c;
}

// Calls f(muscle index, value, context, named) for each muscle an entry
// covers: "all" (named false) or the muscle's own (named true).
template <class F>
void forEachMuscle(const std::map<std::string, json>& entries, const char* field,
                   const MultibodyModel& model, const std::string& ctx, bool all, F f) {
  for (const auto& [key, value] : entries) {
    if ((key == "all") != all) continue;
    const std::string sctx = ctx + ": " + field + "." + key;
    if (all) {
      for (std::size_t m = 0; m < model.muscles.size(); ++m) f(m, value, sctx, false);
      continue;
    }
    std::size_t m = 0;
    while (m < model.muscles.size() && model.muscles[m].name != key) ++m;
    if (m == model.muscles.size())
      throw InputError(ctx + ": field '" + field + "' names \"" + key +
                       "\", which is not a muscle of " + model.source);
    f(m, value, sctx, true);
  }
}

}  // namespace

std::string modelProtocolFormatMarkdown() {
  return protocolTable().markdown() + "\n" + loadTable().markdown();
}

ModelProtocol modelProtocolFromJson(const json& j, const MultibodyModel& model,
                                    const std::string& ctx) {
  const ProtocolFile file = protocolTable().read(j, ctx);
  ModelProtocol p = file.protocol;
  if (!(p.dt_out_s <= p.duration_s))
    throw outOfRange(ctx, "dt_out_s", p.dt_out_s, "(0, duration_s] s");
  validate(p.integrator, ctx + ": integrator");

  for (const Coordinate& c : model.coordinates)
    p.start_posture.push_back(c.default_value);
  for (const auto& [name, value] : file.start_posture) {
    const int c = coordinateIndex(model, name, ctx, "start_posture_deg");
    const Coordinate& k = model.coordinates[static_cast<std::size_t>(c)];
    const double scale = k.kind == CoordinateKind::kRotational ? kRadPerDeg : 1.0;
    const double q = value * scale;
    const std::string field = "start_posture_deg." + name;
    for (const CoordinateCoupler& coupler : model.couplers)
      if (coupler.dependent == c)
        throw InputError(
            ctx + ": field '" + field + "': " + name + " follows " +
            model.coordinates[static_cast<std::size_t>(coupler.independent)].name +
            " through the coupler '" + coupler.name + "'; set that one instead");
    if (k.locked && q != k.default_value)
      throw InputError(ctx + ": field '" + field + "': " + name +
                       " is locked in the model at " +
                       formatNumber(k.default_value / scale));
    if (!(q >= k.range_min && q <= k.range_max))
      throw outOfRange(ctx, field, value,
                       "[" + formatNumber(k.range_min / scale) + ", " +
                           formatNumber(k.range_max / scale) +
                           (scale == 1.0 ? "] m" : "] deg") +
                           " (its range in the model)");
    p.start_posture[static_cast<std::size_t>(c)] = q;
  }

  // "all" first, then each muscle's own entries over it; a muscle named in
  // both stimulation and controllers is an error.
  p.controllers.assign(model.muscles.size(), ControllerParameters{});
  std::vector<bool> named_stimulation(model.muscles.size(), false);
  const auto stimulation = [&](std::size_t m, const json& v, const std::string& sctx,
                               bool named) {
    PiecewiseLinear c = jsonSchedule(v, sctx, "stimulation");
    if (!(c.minValue() >= 0 && c.maxValue() <= 1))
      throw outOfRange(sctx, "stimulation",
                       c.minValue() < 0 ? c.minValue() : c.maxValue(), "[0, 1]");
    p.controllers[m] = ControllerParameters{};
    p.controllers[m].stim_open = c;
    named_stimulation[m] = named_stimulation[m] || named;
  };
  const auto controller = [&](std::size_t m, const json& v, const std::string& sctx,
                              bool named) {
    if (named && named_stimulation[m])
      throw InputError(sctx + ": muscle " + model.muscles[m].name +
                       " has both a 'stimulation' and a 'controllers' entry");
    if (!named && named_stimulation[m]) return;
    ControllerParameters c = controllerTable().read(v, sctx);
    if (c.type != ControllerType::kAlpha && c.type != ControllerType::kReflex &&
        !v.contains("lambda_m"))
      throw InputError(sctx + ": required field 'lambda_m' is missing");
    p.controllers[m] = c;
  };
  if (file.stimulation.count("all") && file.controllers.count("all"))
    throw InputError(ctx + ": fields 'stimulation' and 'controllers' both name \"all\"");
  forEachMuscle(file.stimulation, "stimulation", model, ctx, true, stimulation);
  forEachMuscle(file.controllers, "controllers", model, ctx, true, controller);
  forEachMuscle(file.stimulation, "stimulation", model, ctx, false, stimulation);
  forEachMuscle(file.controllers, "controllers", model, ctx, false, controller);
  for (std::size_t m = 0; m < model.muscles.size(); ++m)
    validate(p.controllers[m], ctx + ": muscle " + model.muscles[m].name);

  for (std::size_t i = 0; i < file.loads.size(); ++i)
    p.loads.push_back(
        {coordinateIndex(model, file.loads[i].coordinate,
                         ctx + ": loads[" + std::to_string(i) + "]", "coordinate"),
         file.loads[i].schedule});
  return p;
}

ModelProtocol readModelProtocol(const std::string& path, const MultibodyModel& model) {
  return modelProtocolFromJson(readJsonFile(path), model, path);
}

}  // namespace ehtm
