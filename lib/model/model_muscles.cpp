#include "model/model_muscles.h"

#include <cmath>
#include <filesystem>

#include "common/field_table.h"
#include "common/input_error.h"
#include "muscle/muscle_file.h"

namespace ehtm {

std::string muscleOverridesPath(const std::string& model_path) {
  return std::filesystem::path(model_path).replace_extension(".ehtm.json").string();
}

std::vector<MuscleParameters> ehtmMuscles(const MultibodyModel& model,
                                          const nlohmann::json& overrides,
                                          const std::string& context) {
  nlohmann::json defaults = nlohmann::json::object(), own = nlohmann::json::object();
  if (!overrides.is_null()) {
    if (!overrides.is_object()) throw InputError(context + ": must be a JSON object");
    for (const auto& [key, value] : overrides.items()) {
      if (key == "description") continue;
      if (key != "defaults" && key != "muscles" && key != "paths")
        throw InputError(context + ": unknown field '" + key +
                         "' (allowed: description, defaults, muscles, paths)");
      if (!value.is_object())
        throw InputError(context + ": field '" + key + "' must be an object");
    }
    defaults = overrides.value("defaults", nlohmann::json::object());
    own = overrides.value("muscles", nlohmann::json::object());
    for (const auto& [name, fields] : own.items()) {
      bool known = false;
      for (const ModelMuscle& m : model.muscles) known |= m.name == name;
      if (!known)
        throw InputError(context + ": muscles: '" + name + "' is no muscle of " +
                         model.name);
    }
  }
  std::vector<MuscleParameters> out;
  for (const ModelMuscle& m : model.muscles) {
    nlohmann::json j{
        {"F_max", m.F_max_N}, {"l_CEopt", m.l_CEopt_m}, {"l_SEE0", m.l_SEE0_m}};
    j.merge_patch(defaults);
    if (own.contains(m.name)) j.merge_patch(own[m.name]);
    out.push_back(muscleParametersFromJson(j, context + ": muscle '" + m.name + "'"));
  }
  return out;
}

void applyPathOverrides(MultibodyModel& model, const nlohmann::json& overrides,
                        const std::string& context) {
  if (!overrides.is_object() || !overrides.contains("paths")) return;
  for (const auto& [name, fields] : overrides["paths"].items()) {
    const std::string ctx = context + ": paths." + name;
    const int m = model.muscleIndex(name);
    if (m < 0) throw InputError(ctx + ": '" + name + "' is no muscle of " + model.name);
    if (!fields.is_object()) throw InputError(ctx + ": must be an object");
    for (const auto& [key, value] : fields.items()) {
      if (key != "path_length_offset_m")
        throw InputError(ctx + ": unknown field '" + key +
                         "' (allowed: path_length_offset_m)");
      const double offset = jsonNumber(value, ctx, key);
      if (!(std::fabs(offset) <= kMaxPathLengthOffset_m))
        throw outOfRange(ctx, key, offset,
                         "[-" + formatNumber(kMaxPathLengthOffset_m) + ", " +
                             formatNumber(kMaxPathLengthOffset_m) + "] m");
      model.muscles[static_cast<std::size_t>(m)].path_length_offset_m = offset;
    }
  }
}

std::vector<MuscleParameters> ehtmMuscles(const MultibodyModel& model,
                                          const std::string& model_path) {
  const std::string path = muscleOverridesPath(model_path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    return ehtmMuscles(model, nlohmann::json(), model.source);
  return ehtmMuscles(model, readJsonFile(path), path);
}

}  // namespace ehtm
