// Writes a rendered RGB-D scan of a scene in the dataset layout that perception reads (the same
// layout a real RGB-D recording is converted to; see README "Dataset layout"), or hands its frames,
// exactly as written, to a caller that maps them in memory.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "render/camera_trajectory.h"
#include "render/depth_noise.h"
#include "render/rgbd_frame.h"
#include "core/progress.h"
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
  bool shadows = true;                     // in the colour images (see Renderer::set_shadows)
};

// The largest camera-pose noise a scan may be given (standard deviations): a SLAM or motion-capture
// pose is off by millimetres to centimetres and a fraction of a degree; beyond 10 cm or 10 degrees
// the frames no longer describe one scene. Checked by the CLI and the pipeline configuration.
inline constexpr double kMaxPoseNoiseM = 0.1;
inline constexpr double kMaxPoseNoiseDeg = 10.0;

// The settings of a scan at size width x height: depth noise and the given camera-pose noise when
// `noise`, none otherwise; `seed` seeds the noise.
RenderSettings scan_settings(int width, int height, int frames, std::uint64_t seed, bool noise, double pose_noise_m,
                             double pose_noise_deg);

// One frame of a scan as render_dataset writes it.
struct ScanFrame {
  int index = 0;
  cv::Mat color;            // CV_8UC3 RGB (color/NNNNNN.png holds it in BGR order)
  cv::Mat depth_mm;         // CV_16UC1 millimetres, 0 = no measurement: depth/NNNNNN.png
  cv::Mat seg;              // CV_16UC1 instance ids: seg/NNNNNN.png
  std::string pose_line;    // "index tx ty tz qx qy qz qw\n" of poses.txt: the pose with its noise
};

// The scan behind render_dataset, frame by frame: depth quantised to the PNGs' 16-bit millimetres,
// poses as the text of poses.txt, so that mapping these frames gives what mapping the files would.
class SceneScan {
 public:
  // Builds the simulation and the renderer; throws RenderError / SceneError with a one-line message.
  SceneScan(const sim::SceneDescription& scene, const RenderSettings& settings);
  ~SceneScan();
  SceneScan(const SceneScan&) = delete;
  SceneScan& operator=(const SceneScan&) = delete;

  int frames() const;
  // Renders the next frame into out (buffers reused); false once every frame has been rendered.
  // Frames come in order because the pose noise is one random sequence over the scan.
  bool next(ScanFrame& out);
  const Intrinsics& intrinsics() const;
  const OrbitSettings& orbit() const;
  const std::string& model_identity() const;   // the compiled model's identity (dataset.json "model")

 private:
  struct State;
  std::unique_ptr<State> state_;
};

struct DatasetSummary {
  int frames = 0;
  double seconds = 0.0;                    // wall time of rendering and writing
};

// Renders and writes DIR/{dataset.json, intrinsics.json, objects.json, poses.txt,
// associations.txt, color/, depth/, seg/}. The dataset is staged in a temporary folder inside DIR
// and moved into place at the end (dataset.json, which marks it complete, last), so an interrupted
// run never leaves a dataset that looks complete. DIR may be absent, empty, or hold an earlier
// dataset of ours, which is replaced whole; a DIR holding anything else (the user's files) is
// refused with RenderError before anything is written. `progress`, if given, is told of each frame.
// Throws RenderError / SceneError / IoError with a one-line message.
DatasetSummary render_dataset(const sim::SceneDescription& scene, const RenderSettings& settings,
                              const std::string& out_dir, core::Progress* progress = nullptr);

}  // namespace semsafe::render
