#include "muscle/muscle_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "common/input_error.h"
#include "common/json_fields.h"
#include "muscle/field_spec.h"

namespace ehtm {
namespace {

using nlohmann::json;

template <class Struct>
bool isSpecField(const std::vector<FieldSpec<Struct>>& specs, const std::string& key) {
  for (const auto& spec : specs) {
    if (key == spec.name) return true;
  }
  return false;
}

ActivationParameters activationFromJson(const json& j, const std::string& context) {
  if (!j.is_object()) {
    throw InputError(context + ": field 'activation' must be an object, got " +
                     std::string(j.type_name()));
  }
  if (!j.contains("model")) {
    throw InputError(context +
                     ": field 'model' is required (one of zajac, hatze, "
                     "hatze_simplified, constant)");
  }
  if (!j.at("model").is_string()) {
    throw InputError(context + ": field 'model' must be a string");
  }
  ActivationParameters a;
  a.model = activationModelFromName(j.at("model").get<std::string>(), context);
  const auto specs = activationFieldSpecs(a.model);
  for (const auto& [key, value] : j.items()) {
    if (key == "model") continue;
    if (!isSpecField(specs, key)) {
      throw InputError(context + ": field '" + key +
                       "' is not a parameter of activation model '" +
                       activationModelName(a.model) + "'");
    }
  }
  if (a.model == ActivationModel::kConstant && !j.contains("q")) {
    throw InputError(context +
                     ": field 'q' is required for the constant activation model");
  }
  for (const auto& spec : specs) {
    if (j.contains(spec.name)) a.*(spec.member) = numberField(j, spec.name, context);
  }
  return a;
}

}  // namespace

ActivationModel activationModelFromName(const std::string& name,
                                        const std::string& context) {
  for (ActivationModel m :
       {ActivationModel::kZajac, ActivationModel::kHatze,
        ActivationModel::kHatzeSimplified, ActivationModel::kConstant}) {
    if (name == activationModelName(m)) return m;
  }
  throw InputError(context + ": field 'model' = \"" + name +
                   "\" is not one of zajac, hatze, hatze_simplified, constant");
}

MuscleParameters muscleParametersFromJson(const json& j, const std::string& context) {
  if (!j.is_object()) {
    throw InputError(context + ": a muscle must be a JSON object, got " +
                     std::string(j.type_name()));
  }
  const auto& specs = muscleFieldSpecs();
  for (const auto& [key, value] : j.items()) {
    if (key != "activation" && !isSpecField(specs, key)) {
      throw InputError(context + ": unknown field '" + key + "'");
    }
  }
  for (const char* required : {"F_max", "l_CEopt", "l_SEE0"}) {
    if (!j.contains(required)) {
      throw InputError(context + ": required field '" + std::string(required) +
                       "' is missing");
    }
  }
  MuscleParameters p;
  for (const auto& spec : specs) {
    if (j.contains(spec.name)) p.*(spec.member) = numberField(j, spec.name, context);
  }
  if (!j.contains("dF_SEE0")) p.dF_SEE0 = 0.4 * p.F_max;
  if (j.contains("activation")) {
    p.activation = activationFromJson(j.at("activation"), context + ": activation");
  }
  validate(p, context);
  return p;
}

json muscleParametersToJson(const MuscleParameters& p) {
  json j = json::object();
  for (const auto& spec : muscleFieldSpecs()) j[spec.name] = p.*(spec.member);
  json a = json::object();
  a["model"] = activationModelName(p.activation.model);
  for (const auto& spec : activationFieldSpecs(p.activation.model)) {
    a[spec.name] = p.activation.*(spec.member);
  }
  j["activation"] = a;
  return j;
}

json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the file for reading");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

MuscleParameters readMuscleFile(const std::string& path) {
  return muscleParametersFromJson(readJsonFile(path), path);
}

}  // namespace ehtm
