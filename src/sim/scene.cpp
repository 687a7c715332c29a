#include "sim/scene.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/data_dir.h"
#include "core/io.h"
#include "core/key_check.h"
#include "sim/scene_json.h"
#include "sim/scene_limits.h"

namespace semsafe::sim {
namespace fs = std::filesystem;

namespace {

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

// A point of the scene (an object's position, a part's centre, a workspace corner) must lie
// within reach of the scene's purpose: see limits::kMaxDistanceFromBase_m.
void check_near_base(const Eigen::Vector3d& p, const std::string& what) {
  if (!(p.norm() <= limits::kMaxDistanceFromBase_m)) {
    std::ostringstream m;
    m << what << " is " << p.norm() << " m from the robot base, beyond the limit of " << limits::kMaxDistanceFromBase_m
      << " m";
    throw SceneError(m.str());
  }
}

ObjectTemplate parse_object(const nlohmann::json& j, const std::string& where) {
  ObjectTemplate t;
  check_keys(j, {"name", "label", "support", "pos", "yaw_deg", "randomize", "parts"}, where);
  t.object.name = json_name(j, "name", where);
  const std::string here = where + " object '" + t.object.name + "'";
  t.object.label = json_name(j, "label", here);
  t.object.is_support = json_bool_or(j, "support", false, here);
  t.pos = json_vec3(j, "pos", here);
  check_near_base(t.pos, here + ": 'pos'");
  const double max_angle = limits::kMaxAbsAngle_deg;
  t.yaw = json_number_in(j, "yaw_deg", 0.0, -max_angle, max_angle, here) * M_PI / 180.0;
  if (j.contains("randomize")) {
    const auto& r = j["randomize"];
    const std::string w = here + " randomize";
    check_keys(r, {"xy_m", "yaw_deg"}, w);
    t.randomize.xy_m = json_number_in(r, "xy_m", 0.0, 0.0, limits::kMaxRandomizeXy_m, w);
    t.randomize.yaw_rad = json_number_in(r, "yaw_deg", 0.0, 0.0, limits::kMaxRandomizeYaw_deg, w) * M_PI / 180.0;
  }
  t.object.parts = parse_parts(j, here, {limits::kMaxHalfExtent_m, limits::kMaxPartsPerObject});
  for (std::size_t i = 0; i < t.object.parts.size(); ++i)
    check_near_base(placement(t.pos, t.yaw) * t.object.parts[i].pose.translation(),
                    here + " parts[" + std::to_string(i) + "]: the centre");
  return t;
}

void parse_scan(const nlohmann::json& c, ScanOrbit& o) {
  check_keys(c, {"lookat", "distance_m", "azimuth_start_deg", "azimuth_end_deg", "elevation_min_deg", "elevation_max_deg"},
             "scan");
  if (c.contains("lookat")) o.lookat = json_vec3(c, "lookat", "scan");
  check_near_base(o.lookat, "scan: 'lookat'");
  if (c.contains("distance_m") && !(json_number_or(c, "distance_m", 0.0, "scan") > 0))
    throw SceneError("scan: 'distance_m' must be positive");
  o.distance_m = json_number_in(c, "distance_m", o.distance_m, 0.0, limits::kMaxScanDistance_m, "scan");
  const double turn = limits::kMaxAbsAngle_deg;
  o.azimuth_start_deg = json_number_in(c, "azimuth_start_deg", o.azimuth_start_deg, -turn, turn, "scan");
  o.azimuth_end_deg = json_number_in(c, "azimuth_end_deg", o.azimuth_end_deg, -turn, turn, "scan");
  o.elevation_min_deg = json_number_in(c, "elevation_min_deg", o.elevation_min_deg, -90.0, 90.0, "scan");
  o.elevation_max_deg = json_number_in(c, "elevation_max_deg", o.elevation_max_deg, -90.0, 90.0, "scan");
}

void parse_workspace(const nlohmann::json& w, Workspace& ws) {
  check_keys(w, {"min", "max"}, "workspace");
  ws.min = json_vec3(w, "min", "workspace");
  ws.max = json_vec3(w, "max", "workspace");
  check_near_base(ws.min, "workspace: 'min'");
  check_near_base(ws.max, "workspace: 'max'");
  if (!(ws.min.array() < ws.max.array()).all()) throw SceneError("workspace: 'min' must be below 'max' on every axis");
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

std::string scenes_dir() { return core::data_dir() + "/scenes"; }
std::string models_dir() { return core::data_dir() + "/models"; }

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
    j = core::parse_json_strict(text);
  } catch (const nlohmann::json::exception& e) {   // parse_error, and out_of_range for 1e999
    throw SceneError(source + ": not valid JSON (" + core::one_line(e.what(), 200) + ")");
  } catch (const core::DuplicateKeyError& e) {
    throw SceneError(source + ": " + e.what());
  }
  if (core::json_depth(j) > core::kMaxJsonDepth)
    throw SceneError(source + ": nested more than " + std::to_string(core::kMaxJsonDepth) + " levels deep");
  try {
    SceneDescription s;
    s.source_path = source;
    s.seed = seed;
    check_keys(j, {"name", "description", "scan", "workspace", "objects"}, "scene");
    s.name = json_name(j, "name", "scene");
    if (j.contains("description")) s.description = json_string(j, "description", "scene");
    if (j.contains("workspace")) parse_workspace(j["workspace"], s.workspace);
    if (j.contains("scan")) parse_scan(j["scan"], s.scan);
    if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty())
      throw SceneError("'objects' must be a non-empty array");
    if (j["objects"].size() > limits::kMaxObjects)
      throw SceneError("'objects' has " + std::to_string(j["objects"].size()) + " entries, more than the limit of " +
                       std::to_string(limits::kMaxObjects));

    std::vector<ObjectTemplate> templates;
    std::size_t parts = 0;
    for (size_t i = 0; i < j["objects"].size(); ++i) {
      templates.push_back(parse_object(j["objects"][i], "objects[" + std::to_string(i) + "]"));
      parts += templates.back().object.parts.size();
    }
    if (parts > limits::kMaxPartsPerScene)
      throw SceneError("the objects have " + std::to_string(parts) + " parts in all, more than the limit of " +
                       std::to_string(limits::kMaxPartsPerScene));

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
  } catch (const nlohmann::json::exception& e) {   // a reader above let a wrong type through
    throw SceneError(source + ": " + core::one_line(e.what(), 200));
  }
}

SceneDescription load_scene(const std::string& name_or_path, std::uint64_t seed) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       fs::path(name_or_path).extension() == ".json";
  const std::string path = is_path ? name_or_path : scenes_dir() + "/" + name_or_path + ".json";
  if (!is_path && !fs::exists(path)) {
    const std::vector<std::string> names = list_scenes();
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    const std::string guess = core::did_you_mean(name_or_path, {names.begin(), names.end()});
    if (names.empty())   // a wrong data folder, not a wrong name: say where we looked
      throw SceneError("unknown scene '" + core::one_line(name_or_path, 60) + "': no scenes in " + scenes_dir() +
                       " (data folder from " + core::locate_data_dir().origin + "; set SEMSAFE_DATA_DIR)");
    throw SceneError("unknown scene '" + core::one_line(name_or_path, 60) + "'" + guess + " (known: " + known + ")");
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
