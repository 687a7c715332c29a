#include "cli/commands.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/hash.h"
#include "render/dataset.h"

namespace semsafe::cli {
namespace {
int g_exit_status = 0;
}

void set_exit_status(int status) { g_exit_status = status; }
int exit_status() { return g_exit_status; }

void run_guarded(const char* command, const std::function<int()>& body) {
  try {
    set_exit_status(body());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semsafe %s: %s\n", command, e.what());
    set_exit_status(kRunErrorExit);
  }
}

core::OutputDir claim_output(const std::string& path, const std::string& command, const nlohmann::json& settings) {
  const std::string id = settings.is_null() ? "" : core::hex64(core::fnv1a64(settings.dump()));
  core::OutputDir dir = core::OutputDir::claim(path, command, id);
  if (dir.stale_temporaries_removed() > 0)
    std::fprintf(stderr, "semsafe %s: %s: removed %d temporary file(s) left by killed runs\n", command.c_str(),
                 path.c_str(), dir.stale_temporaries_removed());
  return dir;
}

void check_held_label(const std::string& held, const char* flag) {
  if (held.empty()) throw std::invalid_argument(std::string(flag) + ": empty ('none' is the word for empty-handed)");
}

CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v)) return "'" + text + "' is not a number";
        if (!std::isfinite(v) || v < lo || v > hi)
          return "'" + text + "' is not a finite number in [" + CLI::detail::to_string(lo) + ", " +
                 CLI::detail::to_string(hi) + "]";
        return "";
      },
      "FLOAT in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

void add_pose_noise_options(CLI::App* cmd, double& pose_noise_m, double& pose_noise_deg) {
  cmd->add_option("--pose-noise-m", pose_noise_m, "Std. dev. of written camera position noise (m, 0 to 0.1)")
      ->check(finite_range(0.0, render::kMaxPoseNoiseM));
  cmd->add_option("--pose-noise-deg", pose_noise_deg, "Std. dev. of written camera rotation noise (deg, 0 to 10)")
      ->check(finite_range(0.0, render::kMaxPoseNoiseDeg));
}

CLI::App& bench_command(CLI::App& app) {
  for (auto* sub : app.get_subcommands({}))
    if (sub->get_name() == "bench") return *sub;
  auto* bench = app.add_subcommand("bench", "Run a benchmark of the paper (tables and figures)");
  bench->require_subcommand(1);
  return *bench;
}

void register_all_commands(CLI::App& app) {
  register_render_commands(app);
  register_run_commands(app);
  register_llm_commands(app);
  register_bench_commands(app);
  register_map_commands(app);
  register_video_commands(app);
}

}  // namespace semsafe::cli
