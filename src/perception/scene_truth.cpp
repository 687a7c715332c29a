#include "perception/scene_truth.h"

#include <algorithm>

namespace semsafe::perception {
namespace {
constexpr double kContact_m = 0.0005;   // closer to another object than rounding: on it or inside it
}  // namespace

std::vector<TruthObject> truth_from_scene(const sim::SceneDescription& scene, double surface_spacing_m) {
  std::vector<TruthObject> truth;
  for (const sim::SceneObject& o : scene.objects) {
    TruthObject t;
    t.name = o.name;
    t.label = o.label;
    t.is_support = o.is_support;
    const sim::SceneObject* obj = &o;
    t.contains = [obj](const Eigen::Vector3d& x) { return obj->contains(x); };
    t.distance = [obj](const Eigen::Vector3d& x) { return obj->distance(x); };
    t.volume_m3 = o.volume();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (const auto& part : o.parts) {
      sum += part.volume() * part.pose.translation();
      total += part.volume();
    }
    t.centroid = total > 0 ? Eigen::Vector3d(sum / total) : o.pose.translation();
    for (const Eigen::Vector3d& x : o.sample_surface(surface_spacing_m)) {
      const bool buried = std::any_of(scene.objects.begin(), scene.objects.end(), [&](const sim::SceneObject& other) {
        return &other != &o && !other.is_support && other.distance(x) <= kContact_m;
      });
      if (buried) ++t.buried_surface_samples;
      else t.surface.push_back(x);
    }
    truth.push_back(std::move(t));
  }
  return truth;
}

}  // namespace semsafe::perception
