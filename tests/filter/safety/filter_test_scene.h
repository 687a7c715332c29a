// A synthetic {laptop, books} tabletop (sizes of scenes/laptop_books.json) with the cup-of-water
// context of the paper (laptop: above + around, caution; constrained rotation), the cup held at
// the TCP, and the helpers the filter tests share: building the filter, exact barrier minima per
// kind, and kinematic rollouts q += u dt.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "envelopes/bounding_fitter.h"
#include "envelopes/build_envelopes.h"
#include "filter/diff_ik.h"
#include "filter/safety_filter.h"
#include "filter/semantic_adapter.h"

namespace semsafe::filter::testing {

inline envelopes::PointSet box_surface(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double spacing) {
  envelopes::PointSet out;
  Eigen::Vector3i n;
  for (int i = 0; i < 3; ++i) n[i] = std::max(1, static_cast<int>(std::ceil(2 * half[i] / spacing)));
  for (int ix = 0; ix <= n.x(); ++ix)
    for (int iy = 0; iy <= n.y(); ++iy)
      for (int iz = 0; iz <= n.z(); ++iz) {
        if (ix != 0 && ix != n.x() && iy != 0 && iy != n.y() && iz != 0 && iz != n.z()) continue;
        out.push_back(center + Eigen::Vector3d(-half.x() + 2 * half.x() * ix / n.x(), -half.y() + 2 * half.y() * iy / n.y(),
                                               -half.z() + 2 * half.z() * iz / n.z()));
      }
  return out;
}

inline std::vector<envelopes::ObjectPoints> laptop_books_objects() {
  return {
      {"table", "table", true, {box_surface(Eigen::Vector3d(0.45, 0, -0.02), Eigen::Vector3d(0.6, 0.75, 0.02), 0.05)}},
      {"laptop", "laptop", false,
       {box_surface(Eigen::Vector3d(0.5, -0.2, 0.009), Eigen::Vector3d(0.16, 0.11, 0.009), 0.02),
        box_surface(Eigen::Vector3d(0.5, -0.063, 0.119), Eigen::Vector3d(0.16, 0.005, 0.105), 0.02)}},
      {"books", "books", false,
       {box_surface(Eigen::Vector3d(0.5, 0.25, 0.016), Eigen::Vector3d(0.12, 0.085, 0.016), 0.02),
        box_surface(Eigen::Vector3d(0.504, 0.247, 0.046), Eigen::Vector3d(0.115, 0.08, 0.014), 0.02),
        box_surface(Eigen::Vector3d(0.508, 0.244, 0.078), Eigen::Vector3d(0.105, 0.075, 0.018), 0.02)}},
  };
}

inline context::SemanticContext cup_of_water_context() {
  context::SemanticContext c;
  c.held = "cup of water";
  c.unsafe_relations = {{"laptop", context::SpatialRelation::kAbove}, {"laptop", context::SpatialRelation::kAround}};
  c.caution = {{"laptop", true}, {"books", false}};
  c.rotation = context::Rotation::kConstrained;
  return c;
}

// The cup of models/held_objects.json: cylinder r 0.035, half-height 0.05 at z 0.02 (TCP frame).
inline HeldObject cup_of_water() {
  return make_held_object("cup of water", {{Eigen::Vector3d(0, 0, 0.02), Eigen::Vector3d(0.035, 0.035, 0.05)}});
}

inline const envelopes::Envelopes& laptop_books_envelopes() {
  static const envelopes::Envelopes e = envelopes::build_envelopes(
      laptop_books_objects(), cup_of_water_context(), envelopes::Workspace{}, envelopes::BoundingSuperquadricFitter());
  return e;
}

inline FilterScene laptop_books_scene(const FilterSettings& s, const context::SemanticContext& c = cup_of_water_context()) {
  return make_filter_scene(laptop_books_envelopes(), c, s, cup_of_water());
}

inline Vector7d to_vector(const fr3::JointArray& a) { return Eigen::Map<const Vector7d>(a.data()); }

// Start: `ready` turned towards +y, TCP at about (0.29, 0.1, 0.49), clear of every envelope.
inline Vector7d start_q() {
  Vector7d q = to_vector(fr3::kReady);
  q[0] = 0.33;
  return q;
}

// The exact smallest h per kind at q (filter::kind_minima over SafetyFilter::evaluate).
inline KindMinima kind_minima(const SafetyFilter& f, const Vector7d& q) {
  std::vector<double> h;
  f.evaluate(q, h);
  return filter::kind_minima(f.group_names(), h);
}

inline double min_of(const KindMinima& m) { return std::min({m.sem, m.env, m.self, m.lim}); }

inline double group_value(const SafetyFilter& f, const Vector7d& q, const std::string& name) {
  std::vector<double> h;
  f.evaluate(q, h);
  const auto it = std::find(f.group_names().begin(), f.group_names().end(), name);
  return it == f.group_names().end() ? std::numeric_limits<double>::quiet_NaN() : h[it - f.group_names().begin()];
}

inline Eigen::Vector3d tcp_position(const Vector7d& q) {
  Fr3Kinematics k;
  k.update(q);
  return k.origin(kFrameTcp);
}

}  // namespace semsafe::filter::testing
