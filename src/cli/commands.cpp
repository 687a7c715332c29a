#include "cli/commands.h"

#include <cstdio>
#include <exception>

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
    set_exit_status(1);
  }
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
