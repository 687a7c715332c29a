#include "sim/held_object.h"

#include <nlohmann/json.hpp>

#include "core/io.h"
#include "sim/scene.h"
#include "sim/scene_json.h"

namespace semsafe::sim {
namespace {

nlohmann::json load_catalogue(std::string& path) {
  path = models_dir() + "/held_objects.json";
  try {
    return nlohmann::json::parse(core::read_text_file(path));
  } catch (const core::IoError& e) {
    throw SceneError(e.what());
  } catch (const nlohmann::json::parse_error& e) {
    throw SceneError(path + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace

std::vector<std::string> list_held_objects() {
  std::string path;
  const auto catalogue = load_catalogue(path);
  std::vector<std::string> names = {"none"};
  for (const auto& [name, value] : catalogue["objects"].items()) names.push_back(name);
  return names;
}

HeldObject load_held_object(const std::string& name) {
  HeldObject h;
  h.name = name;
  if (name.empty() || name == "none") return h;
  std::string path;
  const auto catalogue = load_catalogue(path);
  if (!catalogue.contains("objects") || !catalogue["objects"].is_object())
    throw SceneError(path + ": missing object 'objects'");
  const auto& objects = catalogue["objects"];
  if (!objects.contains(name)) {
    std::string known = "none";
    for (const auto& [n, v] : objects.items()) known += ", " + n;
    throw SceneError("unknown held object '" + name + "' (known: " + known + ")");
  }
  const std::string where = path + ": held object '" + name + "'";
  h.mass_kg = json_number_or(objects[name], "mass_kg", 0.1, where);
  h.parts = parse_parts(objects[name], where);
  return h;
}

}  // namespace semsafe::sim
