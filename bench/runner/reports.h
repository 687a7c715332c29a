// Aggregation of batch results into the paper's Table II and Fig. 5: JSON records, Markdown
// tables with the paper's numbers beside ours, and the data the plot scripts draw.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace semsafe::runner {

struct MeanStd { double mean = 0, std = 0; };
MeanStd mean_std(const std::vector<double>& v);   // sample standard deviation (n - 1); 0 for n < 2

// The paper's Table II cell (violation %, mean and std) for a case, if the paper reports it.
// filter: none | geometric | semantic.
std::optional<MeanStd> paper_table2(const std::string& scene, const std::string& held, const std::string& filter);

// One record per (scene, held, filter) in first-seen order of the summaries: scene, held, filter,
// episodes, violation_pct_mean/std (any kind), per-kind means, task_completion, time_to_goal_s,
// deviation_mean, relaxed_steps, filter_step_us_p50 (mean of the episodes' medians) and
// filter_step_us_p99 (max of the episodes' p99).
nlohmann::json table2_records(const std::vector<nlohmann::json>& summaries);
std::string table2_markdown(const nlohmann::json& records);

// Fig. 5: the TCP angular speed samples of the books scene's semantic episodes, dry sponge vs
// cup of water, with the median and IQR reductions (%, paper 75.39 and 45.67).
struct Fig5Stats {
  std::vector<double> sponge, cup;   // rad/s, pooled over seeds
  double median_sponge = 0, median_cup = 0, iqr_sponge = 0, iqr_cup = 0;
  double median_reduction_pct = 0, iqr_reduction_pct = 0;
};
Fig5Stats fig5_stats(std::vector<double> sponge, std::vector<double> cup);   // throws if either is empty
nlohmann::json to_json(const Fig5Stats& s);   // statistics only (no samples)
std::string fig5_markdown(const Fig5Stats& s);

double quantile(std::vector<double> v, double p);   // linear interpolation, p in [0, 1]

}  // namespace semsafe::runner
