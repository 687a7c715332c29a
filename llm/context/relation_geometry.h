// The one source of truth for what each spatial relation's region is, in numbers and in words:
// the radii and heights below are used by the envelopes (src/envelopes/spatial_relations.h turns
// them into point sets), by the ground-truth checker (bench/runner/violations.h) and, through
// relation_meaning(), by the prompt that asks a model about the relation and by the documentation
// (README.md and llm/data/README.md point here rather than repeat the numbers).
//
// The defaults nest, so that an answer for a wider region implies the narrower ones
// (near => around => next_to; above => on_top_of; below => under):
//   near     every point within near_radius (0.20 m) of the object, in any direction
//   around   within around_radius (0.15 m) of the object's sides, from its bottom to around_radius
//            above its top
//   next_to  within next_to_radius (0.10 m) of the object's sides, at its own height
//   on_top_of  the slab over the object's top, on_top_of_height (0.15 m) high
//   above / below  the column over the top up to the workspace ceiling / under the underside down to
//            the workspace floor; under: from the underside down to the surface the object stands
//            above (a wall cabinet's underside down to the counter); inside: the bounding box
//   left_of / right_of / in_front_of / behind: the half-space on that side, at the object's height
#pragma once

#include <string>

#include "llm/context/semantic_context.h"

namespace semsafe::context {

struct RelationGeometry {
  double near_radius_m = 0.20;
  double around_radius_m = 0.15;
  double next_to_radius_m = 0.10;
  double on_top_of_height_m = 0.15;
};

// The region of r in words, with the numbers of g (as a model is told it).
std::string relation_meaning(SpatialRelation r, const RelationGeometry& g = {});

}  // namespace semsafe::context
