// `semsafe render`: writes the RGB-D dataset of one scene, or of every scene.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "render/dataset.h"
#include "sim/scene.h"

namespace semsafe::cli {

void register_render_commands(CLI::App& app) {
  struct Options {
    std::string scene, out, held = "none";
    int frames = 30, width = 640, height = 480;
    std::uint64_t seed = 0;
    bool noise = false;
    double pose_noise_m = 0.0, pose_noise_deg = 0.0;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("render", "Render a scene's RGB-D dataset headless (OSMesa)");
  cmd->add_option("--scene", opt->scene, "Scene name (scenes/<name>.json), a path, or 'all'")->required();
  cmd->add_option("--out", opt->out, "Output directory (for 'all': one subdirectory per scene)")->required();
  cmd->add_option("--frames", opt->frames, "Number of frames along the orbit")->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", opt->seed, "Placement and noise seed (0 = nominal layout, no randomisation)");
  cmd->add_option("--held", opt->held, "Held object drawn in the gripper");
  cmd->add_option("--width", opt->width, "Image width")->check(CLI::Range(16, 1280));
  cmd->add_option("--height", opt->height, "Image height")->check(CLI::Range(16, 960));
  cmd->add_flag("--noise", opt->noise, "Apply the time-of-flight depth noise model");
  add_pose_noise_options(cmd, opt->pose_noise_m, opt->pose_noise_deg);
  cmd->callback([opt] {
    run_guarded("render", [opt] {
      check_held_label(opt->held);
      render::RenderSettings s;
      s.width = opt->width;
      s.height = opt->height;
      s.frames = opt->frames;
      s.held = opt->held;
      s.depth_noise = opt->noise;
      s.seed = opt->seed;
      s.pose_noise_m = opt->pose_noise_m;
      s.pose_noise_deg = opt->pose_noise_deg;
      const bool all = opt->scene == "all";
      const auto names = all ? sim::list_scenes() : std::vector<std::string>{opt->scene};
      std::vector<sim::SceneDescription> scenes;   // every scene loads before anything is written
      for (const auto& name : names) scenes.push_back(sim::load_scene(name, opt->seed));
      const nlohmann::json settings = {{"scene", opt->scene}, {"frames", s.frames}, {"width", s.width},
                                       {"height", s.height}, {"held", s.held}, {"noise", s.depth_noise},
                                       {"seed", s.seed}, {"pose_noise_m", s.pose_noise_m},
                                       {"pose_noise_deg", s.pose_noise_deg}};
      const core::OutputDir out = claim_output(opt->out, "render", settings);
      core::Progress progress(static_cast<int>(scenes.size()) * s.frames, true, kProgressIntervalS);
      for (const auto& scene : scenes) {
        const std::string dir = all ? opt->out + "/" + scene.name : opt->out;
        const auto summary = render::render_dataset(scene, s, dir, &progress);
        std::printf("render: %s: %d frames (%dx%d) in %.2f s -> %s\n", scene.name.c_str(), summary.frames,
                    s.width, s.height, summary.seconds, dir.c_str());
      }
      return 0;
    });
  });
}

}  // namespace semsafe::cli
