#include "sim/scene_json.h"

#include <cmath>

namespace semsafe::sim {

double json_number_or(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw SceneError(where + ": field '" + key + "' must be a number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) throw SceneError(where + ": field '" + key + "' is not finite");
  return v;
}

Eigen::Vector3d json_vec3(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw SceneError(where + ": missing field '" + key + "'");
  const auto& a = j[key];
  if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
    throw SceneError(where + ": field '" + key + "' must be an array of 3 numbers");
  Eigen::Vector3d v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  if (!v.allFinite()) throw SceneError(where + ": field '" + key + "' is not finite");
  return v;
}

std::vector<Primitive> parse_parts(const nlohmann::json& j, const std::string& where) {
  if (!j.contains("parts") || !j["parts"].is_array() || j["parts"].empty())
    throw SceneError(where + ": 'parts' must be a non-empty array");
  std::vector<Primitive> parts;
  for (size_t i = 0; i < j["parts"].size(); ++i) {
    const auto& pj = j["parts"][i];
    const std::string here = where + " parts[" + std::to_string(i) + "]";
    Primitive p;
    p.name = pj.value("name", "part" + std::to_string(i));
    const auto type_name = json_field<std::string>(pj, "type", here);
    const auto type = parse_primitive_type(type_name);
    if (!type) throw SceneError(here + ": unknown type '" + type_name + "' (box, cylinder, sphere, ellipsoid)");
    p.type = *type;
    const auto& sj = pj.contains("size") ? pj["size"] : nlohmann::json();
    if (p.type == PrimitiveType::kSphere && sj.is_array() && sj.size() == 1 && sj[0].is_number()) {
      p.size = Eigen::Vector3d::Constant(sj[0].get<double>());
    } else if (p.type == PrimitiveType::kCylinder && sj.is_array() && sj.size() == 2 && sj[0].is_number() &&
               sj[1].is_number()) {
      p.size = Eigen::Vector3d(sj[0].get<double>(), sj[0].get<double>(), sj[1].get<double>());
    } else {
      p.size = json_vec3(pj, "size", here);
    }
    if (!(p.size.array() > 0).all()) throw SceneError(here + ": 'size' must be positive");
    const Eigen::Vector3d pos = pj.contains("pos") ? json_vec3(pj, "pos", here) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d e =
        (pj.contains("euler_deg") ? json_vec3(pj, "euler_deg", here) : Eigen::Vector3d::Zero()) * M_PI / 180.0;
    p.pose = Eigen::Isometry3d::Identity();
    p.pose.translation() = pos;
    // Intrinsic x-y-z Euler angles, as MuJoCo's default eulerseq "xyz".
    p.pose.linear() = (Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()) *
                       Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ())).toRotationMatrix();
    if (pj.contains("rgba")) {
      const auto& c = pj["rgba"];
      if (!c.is_array() || c.size() != 4) throw SceneError(here + ": 'rgba' must be 4 numbers");
      for (int k = 0; k < 4; ++k) p.rgba[k] = c[k].get<float>();
    }
    const auto collision = pj.value("collision", std::string("geom"));
    if (collision == "top_plane") {
      if (p.type != PrimitiveType::kBox) throw SceneError(here + ": 'collision' 'top_plane' needs a box");
      p.collision = PartCollision::kTopPlane;
    } else if (collision == "none") {
      p.collision = PartCollision::kNone;
    } else if (collision != "geom") {
      throw SceneError(here + ": unknown 'collision' '" + collision + "' (geom, top_plane, none)");
    }
    parts.push_back(p);
  }
  return parts;
}

}  // namespace semsafe::sim
