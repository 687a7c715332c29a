// MP4 replay of a logged episode (`semsafe video`, `semsafe run --video`): the arm is posed at each
// logged step (no physics) and drawn from a fixed camera, with the semantic envelopes projected
// over the scene, coloured by their barrier value, and the step's CBF values written on the frame.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>

#include "render/renderer.h"

namespace semsafe::runner {

// One-line message naming the file (and line) at fault, or the writer that is missing.
struct VideoError : std::runtime_error { using std::runtime_error::runtime_error; };

struct VideoOptions {
  double fps = 0.0;                 // 0: real time, the episode's control rate / every
  int every = 1;                    // draw every n-th logged step (>= 1)
  int width = 960, height = 720;    // pixels; at most the model's offscreen buffer (1280 x 960)
  // Fixed camera (world frame, m); unset: the episode's scene's default_video_camera.
  std::optional<Eigen::Vector3d> camera_position;
  std::optional<Eigen::Vector3d> camera_lookat;
  bool draw_envelopes = true;       // wireframes of the semantic envelopes
  // Where a perceived episode's map is (its cases_dir); empty: episode_dir/case, as `semsafe run`.
  std::string cases_dir;
  // Barrier value at and above which an envelope is drawn fully green; at or below 0 it is red.
  double h_far = 0.5;
};

// A camera position and the point it looks at (world frame, m).
struct VideoCamera {
  Eigen::Vector3d position, lookat;
};
// The default camera of a scene, chosen so that it sees the arm: for the tabletop scenes from the
// front right over the table; for "kitchen" from the right of the counter and above, under the
// wall cabinet (from the front it would hide the arm). A table here rather than a scene-file key,
// so that scene files stay what the simulation reads. Unknown scenes get the tabletop camera.
VideoCamera default_video_camera(const std::string& scene_name);
// MuJoCo's free camera at `position` looking at `lookat` (they must differ).
render::CameraView camera_view(const Eigen::Vector3d& position, const Eigen::Vector3d& lookat);

struct VideoSummary {
  int frames = 0;
  double fps = 0.0;
  double seconds = 0.0;             // wall time of rebuilding, rendering and encoding
};

// Throws VideoError if the options or the path (it must end in .mp4) cannot make a video: lets a
// caller such as `semsafe run --video` refuse before it runs the episode.
void check_video_options(const VideoOptions& options, const std::string& mp4_path);

// Reads episode_dir/{config.json, context.json, steps.jsonl} (as written by run_episode with
// log_steps), rebuilds the scene, model and envelopes the episode used (its pipeline: ground truth,
// or the map it perceived, which must still be in cases_dir), and writes the video to
// mp4_path (fourcc mp4v) through a temporary file renamed into place, so no half-written video is
// ever left behind. Throws VideoError, robot::ConfigError or sim::SceneError with a one-line message
// (e.g. "DIR/steps.jsonl:12: 'q' must be an array of 7 numbers").
VideoSummary write_episode_video(const std::string& episode_dir, const std::string& mp4_path,
                                 const VideoOptions& options = {});

}  // namespace semsafe::runner
