// Registration of the CLI subcommands. Each cmd_*.cpp adds its subcommand(s) to the app; a
// subcommand's callback records its exit status with set_exit_status(), and reports errors as one
// line on stderr ("semsafe <cmd>: <what>: <problem>") instead of throwing out of main.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <string>

#include "core/output_dir.h"

namespace semsafe::cli {

void register_all_commands(CLI::App& app);

// Runs body; maps exceptions to a one-line message and exit status 1.
void run_guarded(const char* command, const std::function<int()>& body);

// Claims a command's output folder (core/output_dir.h) before anything is written to it, with the
// settings identified by a hash of `settings` (null: the command tracks its settings itself); says
// on stderr how many temporaries of killed runs it removed.
core::OutputDir claim_output(const std::string& path, const std::string& command, const nlohmann::json& settings);

// A held-object label given on the command line: "" is refused ("none" is the word for
// empty-handed). Throws std::invalid_argument naming the flag.
void check_held_label(const std::string& held, const char* flag = "--held");

// A number in [lo, hi], finite: CLI::Range lets NaN through (every comparison with NaN is false).
CLI::Validator finite_range(double lo, double hi);

// --pose-noise-m and --pose-noise-deg: standard deviations of the written camera-pose noise, finite
// and within what a SLAM or motion-capture pose can be off by (10 cm, 10 degrees).
void add_pose_noise_options(CLI::App* cmd, double& pose_noise_m, double& pose_noise_deg);

// Seconds between progress lines off a terminal, for render and map.
inline constexpr double kProgressIntervalS = 5.0;

// Exit statuses: 0 success, 1 an error of the run (bad file, value, model), 2 a usage error.
inline constexpr int kRunErrorExit = 1;
inline constexpr int kUsageErrorExit = 2;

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
