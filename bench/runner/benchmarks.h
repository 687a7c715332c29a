// The paper's benchmarks as batch runs plus reports: Table II (violations of the three filters)
// and Fig. 5 (TCP angular speed, cup of water vs dry sponge). Used by `semsafe bench`.
#pragma once

#include <string>

#include "bench/runner/batch.h"

namespace semsafe::runner {

struct BenchOptions {
  std::string out_dir = "results";
  BatchOptions batch;
  Shard shard;
  bool plots = true;          // PNG plots through python3-matplotlib when available
};

// Outcome of a benchmark run: 0 reports written; 1 some episodes failed; 3 this shard is done but
// other episodes are missing (merge the shards, then rerun into the merged directory).
struct BenchOutcome {
  int status = 0;
  BatchResult batch;
  std::string message;        // one line for the user
};

BenchOutcome run_table2(const BatchSpec& spec, const BenchOptions& options);   // table2.json, table2.md
BenchOutcome run_fig5(const BatchSpec& spec, const BenchOptions& options);     // fig5.json, fig5.md, fig5.png

// Writes the reports from complete episodes in out_dir; false (and the missing ids) if incomplete.
bool write_table2_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, std::string* message);
bool write_fig5_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, bool plots,
                        std::string* message);

// Runs python3 on a script in bench/plots with arguments; false (with a reason) when python3 or
// matplotlib is missing or the script fails.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* reason);

}  // namespace semsafe::runner
