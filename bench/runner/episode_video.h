// MP4 replay of a logged episode (`semsafe video`, `semsafe run --video`): the arm is posed at each
// logged step (no physics) and drawn from a fixed camera, with the semantic envelopes projected
// over the scene, coloured by their barrier value, and the step's CBF values written on the frame.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace semsafe::runner {

// One-line message naming the file (and line) at fault, or the writer that is missing.
struct VideoError : std::runtime_error { using std::runtime_error::runtime_error; };

struct VideoOptions {
  double fps = 0.0;                 // 0: real time, the episode's control rate / every
  int every = 1;                    // draw every n-th logged step (>= 1)
  int width = 960, height = 720;    // pixels; at most the model's offscreen buffer (1280 x 960)
  // Fixed camera (world frame, m). The default looks from the front-left over the table at the
  // arm and the objects in front of it.
  Eigen::Vector3d camera_position = Eigen::Vector3d(2.0, -1.3, 1.45);
  Eigen::Vector3d camera_lookat = Eigen::Vector3d(0.4, 0.0, 0.4);
  bool draw_envelopes = true;       // wireframes of the semantic envelopes
  // Where a perceived episode's map is (its cases_dir); empty: episode_dir/case, as `semsafe run`.
  std::string cases_dir;
  // Barrier value at and above which an envelope is drawn fully green; at or below 0 it is red.
  double h_far = 0.5;
};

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
