#pragma once
// Typed access to JSON fields with errors that name the context (file and
// path inside it), the field and what was expected.

#include <array>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

namespace ehtm {

/// InputError if `object` is not an object or has a key not in `allowed`.
void checkFields(const nlohmann::json& object, std::initializer_list<const char*> allowed,
                 const std::string& context);
const nlohmann::json& requireField(const nlohmann::json& object, const char* key,
                                   const std::string& context);
double numberField(const nlohmann::json& object, const char* key,
                   const std::string& context);
double numberField(const nlohmann::json& object, const char* key,
                   const std::string& context, double fallback);
std::string stringField(const nlohmann::json& object, const char* key,
                        const std::string& context);
std::array<double, 3> vec3Field(const nlohmann::json& object, const char* key,
                                const std::string& context);
/// A direction: vec3Field normalised to length 1; InputError if it is zero.
std::array<double, 3> unitVec3Field(const nlohmann::json& object, const char* key,
                                    const std::string& context);

}  // namespace ehtm
