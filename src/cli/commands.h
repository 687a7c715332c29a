// Registration of the CLI subcommands. Each cmd_*.cpp adds its subcommand(s) to the app; a
// subcommand's callback records its exit status with set_exit_status(), and reports errors as one
// line on stderr ("semsafe <cmd>: <what>: <problem>") instead of throwing out of main.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace semsafe::cli {

void register_all_commands(CLI::App& app);

// Runs body; maps exceptions to a one-line message and exit status 1.
void run_guarded(const char* command, const std::function<int()>& body);

void set_exit_status(int status);
int exit_status();

// The `semsafe bench` subcommand, created on first use; benchmarks add their own sub-subcommands.
CLI::App& bench_command(CLI::App& app);

// Per-area registration functions, one per cmd_*.cpp.
void register_render_commands(CLI::App& app);
void register_run_commands(CLI::App& app);
void register_llm_commands(CLI::App& app);   // synth, eval-synth, bench table1
void register_bench_commands(CLI::App& app);
void register_map_commands(CLI::App& app);     // map (perception)
void register_video_commands(CLI::App& app);   // video (MP4 replay of a logged episode)

}  // namespace semsafe::cli
