// `semsafe run`: one closed-loop episode (teleoperator -> differential IK -> filter -> robot).
#include <cmath>
#include <cstdio>

#include "bench/runner/episode.h"
#include "bench/runner/episode_video.h"
#include "cli/commands.h"
#include "stream/stream_settings.h"

namespace semsafe::cli {

void register_run_commands(CLI::App& app) {
  struct Options {
    runner::EpisodeConfig episode;
    std::string filter = "semantic", filter_mode = "enforce", op, config, backend, out, video, stream_endpoint;
    int steps = 0, video_every = 1;
    bool overwrite = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "Run one closed-loop episode through the safety filter");
  cmd->add_option("--scene", opt->episode.scene, "Scene name or path")->capture_default_str();
  cmd->add_option("--held", opt->episode.held, "Held object ('none' for empty-handed)")->capture_default_str();
  cmd->add_option("--filter", opt->filter, "none | geometric | semantic")->capture_default_str();
  cmd->add_option("--filter-mode", opt->filter_mode,
                  "enforce | monitor (run unfiltered, log what the filter would have done)")->capture_default_str();
  cmd->add_option("--operator", opt->op,
                  "Command source: teleop (scripted teleoperator, default) | adversarial (random dashes at objects) | "
                  "stream (commands from another process over ZeroMQ, src/stream/PROTOCOL.md)");
  cmd->add_option("--stream-endpoint", opt->stream_endpoint,
                  "--operator stream: ZeroMQ endpoint to bind (ipc://PATH or tcp://127.0.0.1:PORT; default "
                  "ipc:///tmp/semsafe-<pid>.sock, or the configuration's stream.endpoint)");
  cmd->add_option("--seed", opt->episode.seed, "Scene layout and operator seed")->capture_default_str();
  cmd->add_option("--steps", opt->steps, "Control steps (default 1350 = 30 s at 45 Hz, or the config's)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_option("--context", opt->episode.context_path,
                  "Semantic context JSON (default: the ground truth of llm/data/constraints.jsonl)");
  cmd->add_option("--config", opt->config, "Run configuration JSON (robot, filter, teleop, episode)");
  cmd->add_option("--backend", opt->backend, "Override the configuration's robot backend (mujoco, franka)");
  cmd->add_option("--out", opt->out, "Output directory")->required();
  cmd->add_option("--video", opt->video,
                  "Also write an MP4 replay (fixed camera, envelopes coloured by h, CBF overlay; semsafe video)");
  cmd->add_flag("--overwrite", opt->overwrite, "Replace an existing --video file");
  cmd->add_option("--video-every", opt->video_every, "Draw every n-th step in the video")->check(CLI::Range(1, 1000000));
  cmd->callback([opt] {
    run_guarded("run", [opt] {
      auto& e = opt->episode;
      if (!opt->config.empty()) runner::apply_config_file(opt->config, e);
      if (!opt->backend.empty()) e.robot.backend = opt->backend;
      if (opt->steps > 0) e.steps = opt->steps;
      e.filter = runner::parse_filter_mode(opt->filter);
      if (opt->filter_mode != "enforce" && opt->filter_mode != "monitor")
        throw std::runtime_error("--filter-mode: unknown mode '" + opt->filter_mode + "' (enforce, monitor)");
      e.monitor = opt->filter_mode == "monitor";
      if (!opt->op.empty()) e.operator_kind = opt->op;
      if (!opt->stream_endpoint.empty()) {
        if (e.operator_kind != "stream") throw std::runtime_error("--stream-endpoint needs --operator stream");
        e.stream = stream::parse_stream_settings({{"endpoint", opt->stream_endpoint}}, "--stream-endpoint", e.stream);
      }
      runner::VideoOptions video;
      video.every = opt->video_every;
      check_held_label(e.held);
      if (!opt->video.empty()) {
        if (!e.log_steps)
          throw std::runtime_error("--video needs the step log (the configuration sets episode.log_steps false)");
        runner::check_video_options(video, opt->video);   // before the episode, not after it
        core::check_output_file(opt->video, opt->overwrite);
      }
      const core::OutputDir out = claim_output(opt->out, "run", runner::to_json(e));
      const auto s = runner::run_episode(e, opt->out);
      std::printf("run: %s held=%s filter=%s%s seed=%llu: %d steps, min h sem %.4g env %.4g self %.4g lim %.4g, "
                  "relaxed %d, safe stops %d -> %s\n",
                  e.scene.c_str(), e.held.c_str(), runner::to_string(e.filter), e.monitor ? " (monitor)" : "",
                  static_cast<unsigned long long>(e.seed), e.steps, s.min_h_sem, s.min_h_env, s.min_h_self,
                  s.min_h_lim, s.relaxed_steps, s.safe_stops, opt->out.c_str());
      if (!opt->video.empty()) {
        const auto v = runner::write_episode_video(opt->out, opt->video, video);
        std::printf("run: video %s: %d frames at %.0f fps (%.1f s)\n", opt->video.c_str(), v.frames, v.fps, v.seconds);
      }
      return 0;
    });
  });
}

}  // namespace semsafe::cli
