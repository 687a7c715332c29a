// `semsafe video`: an MP4 replay of a logged episode (semsafe run --out DIR) from a fixed camera,
// with the semantic envelopes coloured by their barrier values and the step's CBF values overlaid.
#include <cstdio>

#include "bench/runner/episode_video.h"
#include "cli/commands.h"

namespace semsafe::cli {

void register_video_commands(CLI::App& app) {
  struct Options {
    runner::VideoOptions video;
    std::string episode, out;
    std::vector<double> camera, lookat;
    bool no_envelopes = false, overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("video", "Write an MP4 replay of a logged episode with envelopes and CBF values");
  cmd->add_option("--episode", opt->episode, "Episode directory (semsafe run --out DIR, with steps.jsonl)")->required();
  cmd->add_option("--out", opt->out, "Output video (FILE.mp4)")->required();
  cmd->add_option("--every", opt->video.every, "Draw every n-th step")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--fps", opt->video.fps, "Frames per second (default: real time, control rate / every)")
      ->check(finite_range(0.0, 1000.0));
  cmd->add_option("--width", opt->video.width, "Frame width (even, at most 1280)")->capture_default_str()
      ->check(CLI::Range(16, 1280));
  cmd->add_option("--height", opt->video.height, "Frame height (even, at most 960)")->capture_default_str()
      ->check(CLI::Range(16, 960));
  cmd->add_option("--camera", opt->camera, "Camera position x y z (m, world)")->expected(3)
      ->check(finite_range(-100.0, 100.0));
  cmd->add_option("--lookat", opt->lookat, "Point the camera looks at, x y z (m, world)")->expected(3)
      ->check(finite_range(-100.0, 100.0));
  cmd->add_option("--h-far", opt->video.h_far, "Barrier value drawn fully green (red at 0)")->capture_default_str()
      ->check(finite_range(1e-6, 1e6));
  cmd->add_option("--cases-dir", opt->video.cases_dir,
                  "Where a perceived episode's map is (default: DIR/case, where semsafe run puts it)");
  cmd->add_flag("--no-envelopes", opt->no_envelopes, "Do not draw the semantic envelopes");
  cmd->add_flag("--overwrite", opt->overwrite, "Replace an existing --out file");
  cmd->callback([opt] {
    run_guarded("video", [opt] {
      auto& v = opt->video;
      if (!opt->camera.empty()) v.camera_position = Eigen::Vector3d(opt->camera[0], opt->camera[1], opt->camera[2]);
      if (!opt->lookat.empty()) v.camera_lookat = Eigen::Vector3d(opt->lookat[0], opt->lookat[1], opt->lookat[2]);
      v.draw_envelopes = !opt->no_envelopes;
      core::check_output_file(opt->out, opt->overwrite);
      const auto s = runner::write_episode_video(opt->episode, opt->out, v);
      std::printf("video: %s: %d frames (%dx%d, %.4g fps) in %.2f s -> %s\n", opt->episode.c_str(), s.frames, v.width,
                  v.height, s.fps, s.seconds, opt->out.c_str());
      return 0;
    });
  });
}

}  // namespace semsafe::cli
