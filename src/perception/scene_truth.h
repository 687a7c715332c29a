// Ground truth for the map metrics from a simulated scene description (sim::SceneDescription).
#pragma once

#include <vector>

#include "perception/metrics.h"
#include "sim/scene.h"

namespace semsafe::perception {

// One TruthObject per scene object; the scene must outlive the result (contains/distance refer to it).
// surface_spacing_m sets the density of the coverage samples. Samples on or inside another object
// that is not a support (a cutting board lying across a stove's corner) are left out and counted:
// no camera sees them, no arm reaches them, and the other object's envelope is what encloses them.
// Faces resting on a support stay counted, as before.
std::vector<TruthObject> truth_from_scene(const sim::SceneDescription& scene, double surface_spacing_m = 0.005);

}  // namespace semsafe::perception
