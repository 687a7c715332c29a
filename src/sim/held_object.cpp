#include "sim/held_object.h"

#include <nlohmann/json.hpp>

#include "core/io.h"
#include "core/key_check.h"
#include "sim/scene.h"
#include "sim/scene_json.h"
#include "sim/scene_limits.h"

namespace semsafe::sim {
namespace {

std::string catalogue_path() { return models_dir() + "/held_objects.json"; }

// The catalogue's "objects" member, checked for its shape (every entry's contents are checked
// when that entry is loaded).
nlohmann::json load_objects(const std::string& path) {
  nlohmann::json catalogue;
  try {
    catalogue = core::parse_json_strict(core::read_text_file(path));
  } catch (const core::IoError& e) {
    throw SceneError(e.what());
  } catch (const core::DuplicateKeyError& e) {
    throw SceneError(path + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {   // parse_error, and out_of_range for 1e999
    throw SceneError(path + ": not valid JSON (" + core::one_line(e.what(), 200) + ")");
  }
  if (core::json_depth(catalogue) > core::kMaxJsonDepth)
    throw SceneError(path + ": nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
  try {
    check_keys(catalogue, {"comment", "objects"}, "catalogue");
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  }
  if (!catalogue.contains("objects") || !catalogue["objects"].is_object())
    throw SceneError(path + ": missing object 'objects'");
  for (const auto& [name, value] : catalogue["objects"].items()) {
    if (name.empty() || name == "none" || name.size() > limits::kMaxNameLength ||
        core::one_line(name, limits::kMaxNameLength) != name)
      throw SceneError(path + ": held object name '" + core::one_line(name, 60) + "' must have 1 to " +
                       std::to_string(limits::kMaxNameLength) + " printable characters and not be 'none'");
  }
  return catalogue["objects"];
}

HeldObject parse_held_object(const nlohmann::json& entry, const std::string& name, const std::string& path) {
  const std::string where = path + ": held object '" + name + "'";
  HeldObject h;
  h.name = name;
  check_keys(entry, {"mass_kg", "parts"}, where);
  h.mass_kg = json_number_in(entry, "mass_kg", 0.1, 0.0, limits::kMaxHeldMass_kg, where);
  h.parts = parse_parts(entry, where, {limits::kMaxHeldHalfExtent_m, limits::kMaxHeldParts});
  for (std::size_t i = 0; i < h.parts.size(); ++i)
    if (!(h.parts[i].pose.translation().norm() <= limits::kMaxHeldOffset_m))
      throw SceneError(where + " parts[" + std::to_string(i) + "]: 'pos' is more than " +
                       std::to_string(limits::kMaxHeldOffset_m).substr(0, 3) + " m from the TCP");
  return h;
}

}  // namespace

std::vector<std::string> list_held_objects() {
  const auto objects = load_objects(catalogue_path());
  std::vector<std::string> names = {"none"};
  for (const auto& [name, value] : objects.items()) names.push_back(name);
  return names;
}

HeldObject load_held_object(const std::string& name) {
  HeldObject h;
  h.name = name;
  if (name.empty() || name == "none") return h;
  const std::string path = catalogue_path();
  const auto objects = load_objects(path);
  if (!objects.contains(name)) {
    std::string known = "none";
    std::vector<std::string> names;
    for (const auto& [n, v] : objects.items()) {
      known += ", " + n;
      names.push_back(n);
    }
    const std::string guess = core::did_you_mean(name, {names.begin(), names.end()});
    throw SceneError(path + ": unknown held object '" + core::one_line(name, 60) + "'" + guess + " (known: " +
                     core::one_line(known, 400) + ")");
  }
  try {
    return parse_held_object(objects[name], name, path);
  } catch (const nlohmann::json::exception& e) {   // a reader let a wrong type through
    throw SceneError(path + ": held object '" + name + "': " + core::one_line(e.what(), 200));
  }
}

}  // namespace semsafe::sim
