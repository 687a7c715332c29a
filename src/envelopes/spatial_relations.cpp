#include "envelopes/spatial_relations.h"

#include <algorithm>
#include <stdexcept>

namespace semsafe::envelopes {
namespace {

using context::SpatialRelation;

PointSet slab_on_top(const PointSet& part, double height) {
  const double z_top = bounds_of(part).max.z();
  PointSet out;
  out.reserve(part.size() * 2);
  for (const auto& p : part) {
    out.emplace_back(p.x(), p.y(), z_top);
    out.emplace_back(p.x(), p.y(), z_top + height);
  }
  return out;
}

PointSet around(const PointSet& part, double r) { return extrude_vertically(grow_horizontally(part, r), r); }

PointSet member_for(SpatialRelation r, const PointSet& part, const Workspace& ws, double support_top_z,
                    const RelationSettings& s) {
  switch (r) {
    case SpatialRelation::kAbove: return copy_at_height(part, ws.max.z());
    case SpatialRelation::kBelow: return copy_at_height(part, ws.min.z());
    case SpatialRelation::kUnder: return copy_at_height(part, std::max(support_top_z, ws.min.z()));
    case SpatialRelation::kAround: return around(part, s.around_radius_m);
    case SpatialRelation::kNear: return grow_all_directions(part, s.near_radius_m);
    case SpatialRelation::kNextTo: return grow_horizontally(part, s.next_to_radius_m);
    case SpatialRelation::kLeftOf: return sweep_to_workspace(part, s.left, ws);
    case SpatialRelation::kRightOf: return sweep_to_workspace(part, -s.left, ws);
    case SpatialRelation::kInFrontOf: return sweep_to_workspace(part, s.front, ws);
    case SpatialRelation::kBehind: return sweep_to_workspace(part, -s.front, ws);
    case SpatialRelation::kOnTopOf: return slab_on_top(part, s.on_top_of_height_m);
    case SpatialRelation::kInside: break;   // whole-object relation, handled by the caller
  }
  throw std::invalid_argument("relation_point_sets: unknown relation");
}

void check_settings(const RelationSettings& s) {
  for (double v : {s.around_radius_m, s.near_radius_m, s.next_to_radius_m, s.on_top_of_height_m}) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw std::invalid_argument("relation settings: radii and heights must be finite and >= 0");
  }
  for (const Eigen::Vector3d* d : {&s.left, &s.front}) {
    if (!d->allFinite() || std::abs(d->norm() - 1.0) > 1e-9) throw std::invalid_argument("relation settings: directions must be unit vectors");
  }
}

}  // namespace

std::vector<PointSet> relation_point_sets(SpatialRelation r, const std::vector<PointSet>& parts, const Workspace& ws,
                                          double support_top_z, const RelationSettings& settings) {
  if (parts.empty()) throw std::invalid_argument("relation_point_sets: object has no parts");
  check_settings(settings);
  if (r == SpatialRelation::kInside) return {box_corners(bounds_of(concatenate(parts)))};
  std::vector<PointSet> members;
  members.reserve(parts.size());
  for (const PointSet& part : parts) members.push_back(member_for(r, part, ws, support_top_z, settings));
  return members;
}

}  // namespace semsafe::envelopes
