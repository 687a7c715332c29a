// JSON field readers shared by the scene and held-object parsers: each throws SceneError with a
// message naming the field and where it is ("objects[2] object 'laptop': missing field 'pos'").
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "sim/primitive.h"
#include "sim/scene.h"

namespace semsafe::sim {

template <typename T>
T json_field(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw SceneError(where + ": missing field '" + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw SceneError(where + ": field '" + key + "' has the wrong type");
  }
}

double json_number_or(const nlohmann::json& j, const char* key, double fallback, const std::string& where);
Eigen::Vector3d json_vec3(const nlohmann::json& j, const char* key, const std::string& where);
// Reads j["parts"]: [{name, type, size, pos, euler_deg, rgba}], poses relative to the parent frame.
std::vector<Primitive> parse_parts(const nlohmann::json& j, const std::string& where);

}  // namespace semsafe::sim
