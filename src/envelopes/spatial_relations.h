// The twelve spatial relations of the semantic context (context::SpatialRelation), each a precise
// transformation of an object's part point sets into the point sets that the unsafe region's
// members must enclose; build_envelopes() fits one superquadric to each. The radii and heights are
// those of context::RelationGeometry (llm/context/relation_geometry.h).
//
// Frame: the robot base frame = world (x forward, away from the robot, y to the robot's left,
// z up). Directions, as in the project's convention (RelationSettings can change them):
//   left_of  = -y,   right_of = +y,   in_front_of = -x (towards the robot),   behind = +x.
// P is the points of one part, P_all the union of all parts; W the workspace box.
//   above        per part: P ∪ {(x, y, W.max.z)}          the column from the part up to the workspace top (paper)
//   below        per part: P ∪ {(x, y, W.min.z)}          the column from the part down to the workspace bottom
//   under        per part: P ∪ {(x, y, z_support)}        down to the top of the support surface under the
//                                                         object (W.min.z if none): e.g. beneath a wall cabinet
//   around       per part: P grown horizontally by around_radius, then extruded up by around_radius:
//                                                         the part's surroundings and the space just above them
//   near         per part: P grown by near_radius in all directions (a ball around every point)
//   next_to      per part: P grown horizontally by next_to_radius, same height band as the part
//   left_of      per part: P swept along -y to the workspace boundary (likewise right_of +y,
//   right_of / in_front_of / behind                       in_front_of -x, behind +x)
//   inside       one member: the axis-aligned bounding box of P_all (all 8 corners). Its cavity (e.g.
//                the microwave's) is inside; so are the walls, which is the conservative side.
//   on_top_of    per part: the slab over the part's footprint from its top z_top up to
//                z_top + on_top_of_height, i.e. {(x, y, z_top)} ∪ {(x, y, z_top + height)}; the
//                part itself is not part of the region.
// Every relation except on_top_of encloses the object itself. All growths are conservative for the
// convex members the fitter returns (see point_ops.h).
#pragma once

#include <vector>

#include "envelopes/point_ops.h"
#include "llm/context/relation_geometry.h"
#include "llm/context/semantic_context.h"

namespace semsafe::envelopes {

// The radii and heights are context::RelationGeometry's (llm/context/relation_geometry.h: the one
// definition, shared with the ground-truth checker and the model's prompt); this adds the frame.
struct RelationSettings : context::RelationGeometry {
  Eigen::Vector3d left = -Eigen::Vector3d::UnitY();    // left_of sweeps along this, right_of opposite
  Eigen::Vector3d front = -Eigen::Vector3d::UnitX();   // in_front_of sweeps along this, behind opposite
};

// The member point sets of relation r for an object given by its parts (each with >= 4 points).
// support_top_z: top of the support surface under the object (used by "under"); pass W.min.z
// when there is none. Throws std::invalid_argument for an empty part list or a bad setting.
std::vector<PointSet> relation_point_sets(context::SpatialRelation r, const std::vector<PointSet>& parts,
                                          const Workspace& workspace, double support_top_z,
                                          const RelationSettings& settings = {});

}  // namespace semsafe::envelopes
