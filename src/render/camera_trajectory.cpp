#include "render/camera_trajectory.h"

#include <cmath>

namespace semsafe::render {

std::vector<CameraView> orbit_trajectory(const OrbitSettings& s, int frames) {
  std::vector<CameraView> views;
  for (int i = 0; i < frames; ++i) {
    const double t = frames == 1 ? 0.5 : static_cast<double>(i) / (frames - 1);
    CameraView v;
    v.lookat = s.lookat;
    v.distance_m = s.distance_m;
    v.azimuth_deg = s.azimuth_start_deg + t * (s.azimuth_end_deg - s.azimuth_start_deg);
    const double mid = 0.5 * (s.elevation_min_deg + s.elevation_max_deg);
    const double amp = 0.5 * (s.elevation_max_deg - s.elevation_min_deg);
    v.elevation_deg = mid - amp * std::cos(2.0 * M_PI * t);
    views.push_back(v);
  }
  return views;
}

}  // namespace semsafe::render
