// Camera trajectories for synthetic scans: an orbit around the table, as a handheld RGB-D sweep.
#pragma once

#include <vector>

#include "render/renderer.h"
#include "sim/scene.h"

namespace semsafe::render {

// The orbit's parameters are part of the scene description (sim::ScanOrbit).
using OrbitSettings = sim::ScanOrbit;

// N views evenly spread along the orbit (N >= 1; N = 1 gives the middle view).
std::vector<CameraView> orbit_trajectory(const OrbitSettings& settings, int frames);

}  // namespace semsafe::render
