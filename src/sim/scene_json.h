// JSON field readers shared by the scene and held-object parsers: each throws SceneError with a
// message naming the field and where it is ("objects[2] object 'laptop': missing field 'pos'").
// User text in messages goes through core::one_line, so a message stays on one line.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "sim/primitive.h"
#include "sim/scene.h"

namespace semsafe::sim {

// Throws SceneError("<where>: unknown key 'x' (did you mean 'y'?)") for a key not in known, and
// "<where>: must be a JSON object" when j is not one.
void check_keys(const nlohmann::json& j, const std::vector<std::string_view>& known, const std::string& where);

std::string json_string(const nlohmann::json& j, const char* key, const std::string& where);
// A name or label: 1..limits::kMaxNameLength characters, none of them a control character.
std::string json_name(const nlohmann::json& j, const char* key, const std::string& where);
bool json_bool_or(const nlohmann::json& j, const char* key, bool fallback, const std::string& where);
double json_number_or(const nlohmann::json& j, const char* key, double fallback, const std::string& where);
// The same, refused outside [lo, hi] with the range in the message.
double json_number_in(const nlohmann::json& j, const char* key, double fallback, double lo, double hi,
                      const std::string& where);
Eigen::Vector3d json_vec3(const nlohmann::json& j, const char* key, const std::string& where);

struct PartLimits {
  double max_half_extent_m;
  std::size_t max_parts;
};
// Reads j["parts"]: [{name, type, size, pos, euler_deg, rgba, collision}], poses relative to the
// parent frame; sizes in [limits::kMinHalfExtent_m, limits.max_half_extent_m].
std::vector<Primitive> parse_parts(const nlohmann::json& j, const std::string& where, const PartLimits& limits);

}  // namespace semsafe::sim
