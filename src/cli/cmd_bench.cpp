// `semsafe bench table2|fig5|all` and `semsafe bench merge`: the paper's closed-loop benchmarks
// as resumable, parallel, shardable batch runs of episodes (bench/runner/benchmarks.h).
#include <cstdio>
#include <memory>
#include <thread>

#include "bench/runner/benchmarks.h"
#include "cli/commands.h"
#include "llm/synth/evaluation.h"

namespace semsafe::cli {
namespace {

struct BenchArgs {
  std::string config, out = "results", shard = "0/1";
  bool quick = false, no_plots = false;
  int jobs = 0;
};

void add_batch_options(CLI::App* cmd, const std::shared_ptr<BenchArgs>& a, const std::string& default_config) {
  cmd->add_option("--config", a->config, "Run specification JSON (default bench/configs/" + default_config + ")");
  cmd->add_flag("--quick", a->quick, "Use bench/configs/quick.json (a few short episodes)");
  cmd->add_option("--jobs", a->jobs, "Episodes in parallel (default: hardware threads)");
  cmd->add_option("--out", a->out, "Output directory (episodes/, reports)")->capture_default_str();
  cmd->add_option("--shard", a->shard, "Run only shard I of N (I/N, 0-based)")->capture_default_str();
  cmd->add_flag("--no-plots", a->no_plots, "Skip the PNG plots");
}

runner::BenchOptions bench_options(const BenchArgs& a) {
  runner::BenchOptions o;
  o.out_dir = a.out;
  o.shard = runner::parse_shard(a.shard);
  o.batch.jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  o.plots = !a.no_plots;
  return o;
}

std::string spec_path(const BenchArgs& a, const std::string& default_config) {
  if (!a.config.empty()) return a.config;
  return llm::data_dir() + "/bench/configs/" + (a.quick ? "quick.json" : default_config);
}

int report(const char* name, const runner::BenchOutcome& r) {
  std::printf("bench %s: ran %d, reused %d episodes in %.1f s wall (%.0f s simulated, real-time factor %.1f)\n", name,
              r.batch.ran, r.batch.skipped, r.batch.wall_s, r.batch.simulated_s,
              r.batch.wall_s > 0 ? r.batch.simulated_s / r.batch.wall_s : 0.0);
  std::printf("bench %s: %s\n", name, r.message.c_str());
  return r.status;
}

using BenchFn = runner::BenchOutcome (*)(const runner::BatchSpec&, const runner::BenchOptions&);

void add_benchmark(CLI::App& bench, const char* name, const char* help, const std::string& default_config, BenchFn fn) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = bench.add_subcommand(name, help);
  add_batch_options(cmd, args, default_config);
  const std::string command = std::string("bench ") + name;
  cmd->callback([args, name, command, default_config, fn] {
    run_guarded(command.c_str(), [&] {
      const auto spec = runner::load_batch_spec(spec_path(*args, default_config));
      return report(name, fn(spec, bench_options(*args)));
    });
  });
}

}  // namespace

void register_bench_commands(CLI::App& app) {
  CLI::App& bench = bench_command(app);
  add_benchmark(bench, "table2", "Table II: ground-truth violations of no / geometric / semantic filter", "table2.json",
                runner::run_table2);
  add_benchmark(bench, "fig5", "Fig. 5: TCP angular speed, cup of water vs dry sponge (books scene)", "fig5.json",
                runner::run_fig5);

  auto all = std::make_shared<BenchArgs>();
  auto* all_cmd = bench.add_subcommand("all", "Every closed-loop benchmark implemented so far (table2, fig5)");
  add_batch_options(all_cmd, all, "table2.json");
  all_cmd->callback([all] {
    run_guarded("bench all", [&] {
      const auto options = bench_options(*all);
      int status = report("table2", runner::run_table2(runner::load_batch_spec(spec_path(*all, "table2.json")), options));
      // Fig. 5 reuses Table II's books episodes when the settings agree (same ids, same --out).
      BenchArgs fig5 = *all;
      if (!all->quick) fig5.config.clear();
      const int s5 = report("fig5", runner::run_fig5(runner::load_batch_spec(spec_path(fig5, "fig5.json")), options));
      return status != 0 ? status : s5;
    });
  });

  struct MergeArgs { std::vector<std::string> dirs; std::string out; };
  auto merge = std::make_shared<MergeArgs>();
  auto* merge_cmd = bench.add_subcommand("merge", "Merge the episodes of several (sharded) runs into one directory");
  merge_cmd->add_option("dirs", merge->dirs, "Run directories")->required();
  merge_cmd->add_option("--out", merge->out, "Merged output directory")->required();
  merge_cmd->callback([merge] {
    run_guarded("bench merge", [&] {
      const int n = runner::merge_runs(merge->dirs, merge->out);
      std::printf("bench merge: %d episode(s) into %s; run `semsafe bench table2 --out %s` for the tables\n", n,
                  merge->out.c_str(), merge->out.c_str());
      return 0;
    });
  });
}

}  // namespace semsafe::cli
