#include "bench/runner/benchmarks.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bench/runner/reports.h"
#include "core/io.h"
#include "llm/synth/evaluation.h"

namespace semsafe::runner {
namespace {

std::string missing_message(const std::vector<std::string>& missing) {
  return std::to_string(missing.size()) + " episode(s) missing (first: " + missing.front() +
         "); run the other shards, `semsafe bench merge`, then rerun into the merged directory";
}

// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

BenchOutcome run_and_report(const BatchSpec& spec, const BenchOptions& options,
                            const std::function<bool(const std::vector<EpisodeJob>&, std::string*)>& report) {
  BenchOutcome out;
  const auto jobs = expand(spec);
  out.batch = run_batch(select_shard(jobs, options.shard), options.out_dir, options.batch);
  if (!out.batch.failures.empty()) {
    out.status = 1;
    out.message = std::to_string(out.batch.failures.size()) + " episode(s) failed; first: " + out.batch.failures.front();
    return out;
  }
  if (!report(jobs, &out.message)) out.status = 3;
  return out;
}

}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* reason) {
  const std::string path = llm::data_dir() + "/bench/plots/" + script;
  if (!std::filesystem::exists(path)) {
    *reason = "plot script " + path + " not found";
    return false;
  }
  // Debian's interpreter first: python3-matplotlib is installed for it, not for a user's pyenv.
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  if (std::system((python + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0) {
    *reason = "python3-matplotlib is not installed (scripts/install_deps.sh installs it); PNG skipped";
    return false;
  }
  std::string cmd = python + " " + shell_quote(path);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  if (std::system(cmd.c_str()) != 0) {
    *reason = "plot script " + script + " failed";
    return false;
  }
  return true;
}

bool write_table2_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, std::string* message) {
  std::vector<std::string> missing;
  const auto summaries = collect_summaries(jobs, out_dir, &missing);
  if (!missing.empty()) {
    *message = missing_message(missing);
    return false;
  }
  const auto records = table2_records(summaries);
  core::write_file_atomic(out_dir + "/table2.json", records.dump(2) + "\n");
  core::write_file_atomic(out_dir + "/table2.md",
                          "# Table II: share of time steps violating C_sem, C_env, C_self or C_lim (ground truth)\n\n" +
                              table2_markdown(records));
  *message = "wrote " + out_dir + "/table2.json and table2.md (" + std::to_string(summaries.size()) + " episodes)";
  return true;
}

bool write_fig5_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, bool plots,
                        std::string* message) {
  std::vector<double> sponge, cup;
  std::vector<std::string> missing;
  for (const auto& job : jobs) {
    const auto& c = job.config;
    if (c.scene != "books" || c.filter != FilterMode::kSemantic || (c.held != "dry sponge" && c.held != "cup of water"))
      continue;
    const std::string dir = episode_dir(out_dir, job.id);
    if (!episode_complete(dir, c) || !std::filesystem::exists(dir + "/angular_speed.json")) {
      missing.push_back(job.id);
      continue;
    }
    const auto samples = nlohmann::json::parse(core::read_text_file(dir + "/angular_speed.json"));
    auto& into = c.held == "dry sponge" ? sponge : cup;
    for (const auto& v : samples) into.push_back(v.get<double>());
  }
  if (!missing.empty()) {
    *message = missing_message(missing);
    return false;
  }
  const Fig5Stats s = fig5_stats(sponge, cup);   // throws when the spec has no such episodes
  core::write_file_atomic(out_dir + "/fig5.json", to_json(s).dump(2) + "\n");
  core::write_file_atomic(out_dir + "/fig5_samples.json",
                          nlohmann::json({{"dry sponge", s.sponge}, {"cup of water", s.cup}}).dump() + "\n");
  core::write_file_atomic(out_dir + "/fig5.md",
                          "# Fig. 5: TCP angular speed in the books scene, semantic filter\n\n" + fig5_markdown(s));
  *message = "wrote " + out_dir + "/fig5.json and fig5.md";
  std::string reason;
  if (plots) {
    if (run_plot_script("fig5.py", {out_dir + "/fig5_samples.json", out_dir + "/fig5.png"}, &reason))
      *message += " and fig5.png";
    else
      *message += " (" + reason + ")";
  }
  return true;
}

BenchOutcome run_table2(const BatchSpec& spec, const BenchOptions& options) {
  return run_and_report(spec, options, [&](const auto& jobs, std::string* m) {
    return write_table2_reports(jobs, options.out_dir, m);
  });
}

BenchOutcome run_fig5(const BatchSpec& spec, const BenchOptions& options) {
  return run_and_report(spec, options, [&](const auto& jobs, std::string* m) {
    return write_fig5_reports(jobs, options.out_dir, options.plots, m);
  });
}

}  // namespace semsafe::runner
