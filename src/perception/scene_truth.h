// Ground truth for the map metrics from a simulated scene description (sim::SceneDescription).
#pragma once

#include <vector>

#include "perception/metrics.h"
#include "sim/scene.h"

namespace semsafe::perception {

// One TruthObject per scene object; the scene must outlive the result (contains/distance refer to it).
// surface_spacing_m sets the density of the coverage samples.
std::vector<TruthObject> truth_from_scene(const sim::SceneDescription& scene, double surface_spacing_m = 0.005);

}  // namespace semsafe::perception
