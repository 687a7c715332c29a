// The paper's benchmarks as batch runs plus reports: Table II (violations of the three filters),
// Fig. 4 (caution: -dh/dt against alpha and alpha_c), Fig. 5 (TCP angular speed, cup of water vs
// dry sponge), Fig. 6 (kitchen task policies, semantic vs geometric) and the Table III analogue
// (pick-and-place throughput and violations). Used by `semsafe bench`.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "bench/runner/batch.h"
#include "bench/runner/reports.h"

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
// Episodes must log steps (episode "log_steps": true) and use a task policy ("task:<name>").
BenchOutcome run_fig4(const BatchSpec& spec, const BenchOptions& options);     // fig4.json, fig4.md, fig4.png
BenchOutcome run_kitchen(const BatchSpec& spec, const BenchOptions& options);  // fig6.json, fig6.md, fig6.png
// What is wrong with where an episode starts (its robot's initial_pose in its scene and seed),
// judged against the held object's true context: GroundTruthChecker::problems_at. Empty: a safe
// start. The kitchen report warns about every episode for which it is not empty.
std::vector<std::string> start_problems(const EpisodeConfig& config);
// Episodes use a cyclic task policy (task:pick_place_books); no step logs needed.
BenchOutcome run_table3(const BatchSpec& spec, const BenchOptions& options);   // table3.json, table3.md

// Writes the reports from complete episodes in out_dir; false (and the missing ids) if incomplete.
bool write_table2_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, std::string* message);
bool write_fig5_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, bool plots,
                        std::string* message);

bool write_fig4_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, bool plots,
                        std::string* message);
bool write_fig6_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, bool plots,
                        std::string* message);
bool write_table3_reports(const std::vector<EpisodeJob>& jobs, const std::string& out_dir, std::string* message);

// The series of min over barriers "h_sem_<object>_*" from an episode's steps.jsonl, and the TCP of
// each step. Throws core::IoError / std::runtime_error naming the file when it is missing or bad.
struct StepTrace {
  BarrierSeries series;
  std::vector<Eigen::Vector3d> tcp;
};
StepTrace read_step_trace(const std::string& steps_path, const std::string& object);

// Runs python3 on a script in bench/plots with arguments; false (with a reason) when python3 or
// matplotlib is missing or the script fails.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* reason);

}  // namespace semsafe::runner
