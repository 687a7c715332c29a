// Camera trajectories for synthetic scans: an orbit around the table, as a handheld RGB-D sweep.
#pragma once

#include <vector>

#include "render/renderer.h"

namespace semsafe::render {

struct OrbitSettings {
  Eigen::Vector3d lookat = Eigen::Vector3d(0.5, 0.0, 0.1);   // m, world
  double distance_m = 1.3;
  double azimuth_start_deg = 110.0;   // the sweep covers the side of the table facing away from the robot
  double azimuth_end_deg = 250.0;
  double elevation_min_deg = -50.0;   // elevation oscillates once over the sweep
  double elevation_max_deg = -25.0;
};

// N views evenly spread along the orbit (N >= 1; N = 1 gives the middle view).
std::vector<CameraView> orbit_trajectory(const OrbitSettings& settings, int frames);

}  // namespace semsafe::render
