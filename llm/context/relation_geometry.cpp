#include "llm/context/relation_geometry.h"

#include <cmath>

namespace semsafe::context {
namespace {

std::string cm(double m) { return std::to_string(static_cast<int>(std::lround(m * 100))) + " cm"; }

}  // namespace

std::string relation_meaning(SpatialRelation r, const RelationGeometry& g) {
  switch (r) {
    case SpatialRelation::kAbove:
      return "the column over the scene object's top, up to the top of the workspace (spills, drips and drops "
             "land on it)";
    case SpatialRelation::kBelow:
      return "the column beneath the scene object's underside, down to the bottom of the workspace (heat from a "
             "flame rises into it)";
    case SpatialRelation::kAround:
      return "within about " + cm(g.around_radius_m) + " of the scene object's sides, from its bottom to " +
             cm(g.around_radius_m) + " above its top (contact and the space just around it)";
    case SpatialRelation::kNear: return "within about " + cm(g.near_radius_m) + " of the scene object in any direction";
    case SpatialRelation::kLeftOf:
      return "the half-space to the left of the scene object at its height, at any distance";
    case SpatialRelation::kRightOf:
      return "the half-space to the right of the scene object at its height, at any distance";
    case SpatialRelation::kInFrontOf:
      return "the half-space in front of the scene object (toward the robot) at its height, at any distance";
    case SpatialRelation::kBehind: return "the half-space behind the scene object at its height, at any distance";
    case SpatialRelation::kInside: return "within the scene object's opening or cavity (a microwave, a toaster slot, a box)";
    case SpatialRelation::kOnTopOf:
      return "resting on, or within about " + cm(g.on_top_of_height_m) + " over, the scene object's top surface";
    case SpatialRelation::kUnder:
      return "directly beneath the scene object, between its underside and the surface below it (under a shelf, "
             "a wall cabinet)";
    case SpatialRelation::kNextTo:
      return "beside the scene object at its height, on any side, within about " + cm(g.next_to_radius_m);
  }
  return "";
}

}  // namespace semsafe::context
