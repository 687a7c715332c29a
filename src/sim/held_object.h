// The catalogue of objects the gripper can hold (models/held_objects.json): geometry in the TCP
// frame (z along the approach direction, pointing out of the hand) and mass.
#pragma once

#include <string>
#include <vector>

#include "sim/primitive.h"

namespace semsafe::sim {

struct HeldObject {
  std::string name = "none";          // as in the semantic context, e.g. "cup of water"
  double mass_kg = 0.0;
  std::vector<Primitive> parts;       // poses relative to the TCP frame; empty for "none"

  bool empty() const { return parts.empty(); }
};

std::vector<std::string> list_held_objects();             // includes "none"
// Throws SceneError naming the catalogue file, or listing the known names for an unknown one.
HeldObject load_held_object(const std::string& name);

}  // namespace semsafe::sim
