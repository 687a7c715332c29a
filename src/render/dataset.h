// Writes a rendered RGB-D scan of a scene in the dataset layout that perception reads (the same
// layout a real RGB-D recording is converted to; see README "Dataset layout").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "render/camera_trajectory.h"
#include "render/depth_noise.h"
#include "sim/scene.h"

namespace semsafe::render {

struct RenderSettings {
  int width = 640, height = 480;
  int frames = 30;
  std::string held = "none";               // held object drawn in the gripper
  std::string robot_pose = "ready";        // keyframe of the arm while scanning
  bool depth_noise = false;
  DepthNoiseSettings noise;
  double pose_noise_m = 0.0;               // Gaussian noise on the *written* camera poses, as from
  double pose_noise_deg = 0.0;             //   visual-inertial SLAM (the images use the true pose)
  std::uint64_t seed = 0;                  // noise seed (the scene's own seed sets its layout)
  std::optional<OrbitSettings> orbit;      // default: the scene's own scan orbit
};

// The settings of a scan at size width x height: depth noise and the given camera-pose noise when
// `noise`, none otherwise; `seed` seeds the noise.
RenderSettings scan_settings(int width, int height, int frames, std::uint64_t seed, bool noise, double pose_noise_m,
                             double pose_noise_deg);

struct DatasetSummary {
  int frames = 0;
  double seconds = 0.0;                    // wall time of rendering and writing
};

// Renders and writes DIR/{dataset.json, intrinsics.json, objects.json, poses.txt,
// associations.txt, color/, depth/, seg/}. The dataset is built in a sibling temporary directory
// and renamed into place at the end, so an interrupted run leaves no half-written DIR; an existing
// DIR is replaced. Throws RenderError / SceneError / IoError with a one-line message.
DatasetSummary render_dataset(const sim::SceneDescription& scene, const RenderSettings& settings,
                              const std::string& out_dir);

}  // namespace semsafe::render
