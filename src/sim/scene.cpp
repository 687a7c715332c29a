#include "sim/scene.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "core/io.h"
#include "sim/scene_json.h"

namespace semsafe::sim {
namespace fs = std::filesystem;

#ifndef SEMSAFE_SOURCE_DATA_DIR
#define SEMSAFE_SOURCE_DATA_DIR "."
#endif

namespace {

std::string data_dir() {
  if (const char* env = std::getenv("SEMSAFE_DATA_DIR"); env && *env) return env;
  return SEMSAFE_SOURCE_DATA_DIR;
}

struct Randomize { double xy_m = 0.0, yaw_rad = 0.0; };

struct ObjectTemplate {
  SceneObject object;             // parts in the object frame
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Randomize randomize;
};

Eigen::Isometry3d placement(const Eigen::Vector3d& pos, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = pos;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

SceneObject place(const ObjectTemplate& t, const Eigen::Vector3d& pos, double yaw) {
  SceneObject o = t.object;
  o.pose = placement(pos, yaw);
  for (auto& p : o.parts) p.pose = o.pose * p.pose;
  return o;
}

void footprint(const SceneObject& o, Eigen::Vector2d& lo, Eigen::Vector2d& hi) {
  lo = Eigen::Vector2d::Constant(1e9);
  hi = Eigen::Vector2d::Constant(-1e9);
  for (const auto& p : o.parts) {
    Eigen::Vector3d a, b;
    p.bounding_box(a, b);
    lo = lo.cwiseMin(a.head<2>());
    hi = hi.cwiseMax(b.head<2>());
  }
}

bool footprints_overlap(const SceneObject& a, const SceneObject& b) {
  Eigen::Vector2d alo, ahi, blo, bhi;
  footprint(a, alo, ahi);
  footprint(b, blo, bhi);
  return (alo.array() < bhi.array()).all() && (blo.array() < ahi.array()).all();
}

ObjectTemplate parse_object(const nlohmann::json& j, const std::string& where) {
  ObjectTemplate t;
  t.object.name = json_field<std::string>(j, "name", where);
  const std::string here = where + " object '" + t.object.name + "'";
  t.object.label = json_field<std::string>(j, "label", here);
  t.object.is_support = j.value("support", false);
  t.pos = json_vec3(j, "pos", here);
  t.yaw = json_number_or(j, "yaw_deg", 0.0, here) * M_PI / 180.0;
  if (j.contains("randomize")) {
    const auto& r = j["randomize"];
    t.randomize.xy_m = json_number_or(r, "xy_m", 0.0, here + " randomize");
    t.randomize.yaw_rad = json_number_or(r, "yaw_deg", 0.0, here + " randomize") * M_PI / 180.0;
  }
  t.object.parts = parse_parts(j, here);
  return t;
}

}  // namespace

bool SceneObject::contains(const Eigen::Vector3d& x) const {
  return std::any_of(parts.begin(), parts.end(), [&](const Primitive& p) { return p.contains(x); });
}

double SceneObject::distance(const Eigen::Vector3d& x) const {
  double d = 1e9;
  for (const auto& p : parts) d = std::min(d, p.distance(x));
  return d;
}

double SceneObject::volume() const {
  double v = 0;
  for (const auto& p : parts) v += p.volume();
  return v;
}

std::vector<Eigen::Vector3d> SceneObject::sample_surface(double spacing_m) const {
  std::vector<Eigen::Vector3d> all;
  for (const auto& p : parts) {
    for (const auto& x : p.sample_surface(spacing_m)) all.push_back(x);
  }
  return all;
}

const SceneObject* SceneDescription::find(std::string_view object_name) const {
  for (const auto& o : objects)
    if (o.name == object_name) return &o;
  return nullptr;
}

const SceneObject* SceneDescription::find_instance(int id) const {
  for (const auto& o : objects)
    if (o.instance_id == id) return &o;
  return nullptr;
}

std::vector<std::string> SceneDescription::labels() const {
  std::vector<std::string> out;
  for (const auto& o : objects)
    if (std::find(out.begin(), out.end(), o.label) == out.end()) out.push_back(o.label);
  return out;
}

std::string scenes_dir() { return data_dir() + "/scenes"; }
std::string models_dir() { return data_dir() + "/models"; }

std::vector<std::string> list_scenes() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scenes_dir(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

SceneDescription parse_scene(const std::string& text, const std::string& source, std::uint64_t seed) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw SceneError(source + ": not valid JSON (" + e.what() + ")");
  }
  try {
    SceneDescription s;
    s.source_path = source;
    s.seed = seed;
    s.name = json_field<std::string>(j, "name", "scene");
    s.description = j.value("description", "");
    if (j.contains("workspace")) {
      s.workspace.min = json_vec3(j["workspace"], "min", "workspace");
      s.workspace.max = json_vec3(j["workspace"], "max", "workspace");
    }
    if (j.contains("scan")) {
      const auto& c = j["scan"];
      auto& o = s.scan;
      if (c.contains("lookat")) o.lookat = json_vec3(c, "lookat", "scan");
      o.distance_m = json_number_or(c, "distance_m", o.distance_m, "scan");
      o.azimuth_start_deg = json_number_or(c, "azimuth_start_deg", o.azimuth_start_deg, "scan");
      o.azimuth_end_deg = json_number_or(c, "azimuth_end_deg", o.azimuth_end_deg, "scan");
      o.elevation_min_deg = json_number_or(c, "elevation_min_deg", o.elevation_min_deg, "scan");
      o.elevation_max_deg = json_number_or(c, "elevation_max_deg", o.elevation_max_deg, "scan");
      if (!(o.distance_m > 0)) throw SceneError("scan: 'distance_m' must be positive");
    }
    if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty())
      throw SceneError("'objects' must be a non-empty array");

    std::vector<ObjectTemplate> templates;
    for (size_t i = 0; i < j["objects"].size(); ++i)
      templates.push_back(parse_object(j["objects"][i], "objects[" + std::to_string(i) + "]"));

    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (size_t i = 0; i < templates.size(); ++i) {
      const auto& t = templates[i];
      for (const auto& other : s.objects)
        if (other.name == t.object.name) throw SceneError("duplicate object name '" + t.object.name + "'");
      SceneObject placed = place(t, t.pos, t.yaw);
      const bool randomised = seed != 0 && (t.randomize.xy_m > 0 || t.randomize.yaw_rad > 0);
      for (int attempt = 0; randomised && attempt < 50; ++attempt) {
        const Eigen::Vector3d pos = t.pos + t.randomize.xy_m * Eigen::Vector3d(unit(rng), unit(rng), 0.0);
        SceneObject candidate = place(t, pos, t.yaw + t.randomize.yaw_rad * unit(rng));
        const bool collides = !candidate.is_support &&
            std::any_of(s.objects.begin(), s.objects.end(), [&](const SceneObject& o) {
              return !o.is_support && footprints_overlap(o, candidate);
            });
        if (!collides) {
          placed = std::move(candidate);
          break;
        }
      }
      placed.instance_id = static_cast<int>(i) + 1;
      s.objects.push_back(std::move(placed));
    }
    return s;
  } catch (const SceneError& e) {
    throw SceneError(source + ": " + e.what());
  }
}

SceneDescription load_scene(const std::string& name_or_path, std::uint64_t seed) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       fs::path(name_or_path).extension() == ".json";
  const std::string path = is_path ? name_or_path : scenes_dir() + "/" + name_or_path + ".json";
  if (!is_path && !fs::exists(path)) {
    std::string known;
    for (const auto& n : list_scenes()) known += (known.empty() ? "" : ", ") + n;
    throw SceneError("unknown scene '" + name_or_path + "' (known: " + known + ")");
  }
  std::string text;
  try {
    text = core::read_text_file(path);
  } catch (const core::IoError& e) {
    throw SceneError(e.what());
  }
  return parse_scene(text, path, seed);
}

}  // namespace semsafe::sim
