#include "common/json_fields.h"

#include <cmath>

#include "common/input_error.h"

namespace ehtm {

void checkFields(const nlohmann::json& object, std::initializer_list<const char*> allowed,
                 const std::string& context) {
  if (!object.is_object()) {
    throw InputError(context + ": expected a JSON object, got " +
                     std::string(object.type_name()));
  }
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || item.key() == a;
    if (!known) throw InputError(context + ": unknown field '" + item.key() + "'");
  }
}

const nlohmann::json& requireField(const nlohmann::json& object, const char* key,
                                   const std::string& context) {
  if (!object.contains(key)) {
    throw InputError(context + ": required field '" + std::string(key) + "' is missing");
  }
  return object.at(key);
}

double numberField(const nlohmann::json& object, const char* key,
                   const std::string& context) {
  const nlohmann::json& v = requireField(object, key, context);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw InputError(context + ": field '" + std::string(key) +
                     "' must be a number, got " + v.dump());
  }
  return v.get<double>();
}

double numberField(const nlohmann::json& object, const char* key,
                   const std::string& context, double fallback) {
  return object.contains(key) ? numberField(object, key, context) : fallback;
}

std::string stringField(const nlohmann::json& object, const char* key,
                        const std::string& context) {
  const nlohmann::json& v = requireField(object, key, context);
  if (!v.is_string()) {
    throw InputError(context + ": field '" + std::string(key) +
                     "' must be a string, got " + v.dump());
  }
  return v.get<std::string>();
}

std::array<double, 3> vec3Field(const nlohmann::json& object, const char* key,
                                const std::string& context) {
  const nlohmann::json& v = requireField(object, key, context);
  if (!v.is_array() || v.size() != 3) {
    throw InputError(context + ": field '" + std::string(key) +
                     "' must be an array of 3 numbers, got " + v.dump());
  }
  std::array<double, 3> out{};
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) {
      throw InputError(context + ": field '" + std::string(key) +
                       "' must be an array of 3 numbers, got " + v.dump());
    }
    out[i] = v[i].get<double>();
  }
  return out;
}

std::array<double, 3> unitVec3Field(const nlohmann::json& object, const char* key,
                                    const std::string& context) {
  std::array<double, 3> v = vec3Field(object, key, context);
  const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(norm > 1e-9))
    throw InputError(context + ": field '" + std::string(key) + "' must not be zero");
  for (double& c : v) c /= norm;
  return v;
}

}  // namespace ehtm
