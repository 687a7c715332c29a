// semsafe: one command-line program with a subcommand per stage of the pipeline.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"

int main(int argc, char** argv) {
  // Logs go to stderr: stdout carries JSON and tables that users pipe on.
  spdlog::set_default_logger(spdlog::stderr_color_mt("semsafe"));
  CLI::App app{"semsafe: semantic safety filter simulation and benchmarking harness for the FR3"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("semsafe ") + SEMSAFE_VERSION);
  // Usage errors as one line, like every other error of the CLI.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("semsafe: ") + e.what() + " (see --help)\n";
  });
  semsafe::cli::register_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2 (errors of a run exit 1), whatever
    // CLI11's own code for it (105, 106, ...).
    return app.exit(e) == 0 ? 0 : semsafe::cli::kUsageErrorExit;
  }
  return semsafe::cli::exit_status();
}
