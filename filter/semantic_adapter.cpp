#include "filter/semantic_adapter.h"

#include <cmath>

namespace semsafe::filter {

Eigen::Vector2d rotation_weights(const context::SemanticContext& c, const FilterSettings& s) {
  return c.rotation == context::Rotation::kConstrained ? s.w_rot_constrained : Eigen::Vector2d::Zero();
}

FilterScene make_filter_scene(const envelopes::Envelopes& envelopes, const context::SemanticContext& c,
                              const FilterSettings& s, const HeldObject& held, const Eigen::Isometry3d& base) {
  FilterScene scene;
  for (const envelopes::SemanticEnvelope& e : envelopes.semantic) {
    scene.semantic.push_back({e.name(), e.members, e.caution ? s.alpha_sem.with_weight(s.caution_weight) : s.alpha_sem});
  }
  for (const envelopes::EnvironmentEnvelope& e : envelopes.environment) {
    scene.environment.push_back({e.object, e.members, e.caution ? s.alpha_env.with_weight(s.caution_weight) : s.alpha_env});
  }
  scene.held = held;
  scene.w_rot = rotation_weights(c, s);
  scene.base = base;
  return scene;
}

HeldObject make_held_object(const std::string& name, const std::vector<HeldPartBox>& parts) {
  HeldObject h;
  h.name = name;
  for (const HeldPartBox& p : parts) {
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
      h.points_tcp.push_back(p.center_tcp + p.rotation_tcp * corner.cwiseProduct(p.half_extents));
    }
    int axis;
    const double longest = p.half_extents.maxCoeff(&axis);
    Eigen::Vector3d cross = p.half_extents;
    cross[axis] = 0.0;
    const double cross_radius = std::max(cross.maxCoeff(), 0.005);
    const int n = std::max(1, static_cast<int>(std::ceil(longest / cross_radius)));
    Eigen::Vector3d slice = p.half_extents;
    slice[axis] = longest / n;
    const double radius = slice.norm();   // a sphere around a slice's centre holds the slice box
    for (int i = 0; i < n; ++i) {
      const double offset = -longest + (2 * i + 1) * longest / n;
      h.spheres.push_back({p.center_tcp + p.rotation_tcp.col(axis) * offset, radius});
    }
  }
  return h;
}

}  // namespace semsafe::filter
