// Aggregation of batch results into the paper's Table II, Fig. 4, Fig. 5, Fig. 6 and Table III:
// JSON records, Markdown tables with the paper's numbers beside ours, and the data the plot
// scripts draw.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>

#include <optional>
#include <string>
#include <vector>

#include "filter/barriers/class_k.h"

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

// One barrier's values over an episode's control steps (t in s, h dimensionless g - 1).
struct BarrierSeries {
  std::vector<double> t, h;
};

// Fig. 4: the approach samples of a series, (h_k, -(h_{k+1} - h_k) / (t_{k+1} - t_k)) for every
// step with 0 < h_k <= h_max that moves toward the boundary (h_{k+1} < h_k). Paired with h_k
// because the filter bounds the step from k by alpha(h_k).
struct ApproachSample { double h = 0, rate = 0; };   // rate = -dh/dt, 1/s
std::vector<ApproachSample> approach_samples(const BarrierSeries& s, double h_max);
// Time from the first downward crossing of `from` (h > from before it) to the first h <= level
// after it, s; -1 if either never happens.
double time_between_levels(const BarrierSeries& s, double from, double level);

// Lowest h from the first downward crossing of `from` on (how close the approach came); +inf if
// the series never crosses it from above.
double closest_approach(const BarrierSeries& s, double from);

struct Fig4Run {
  std::string label;          // the case, e.g. "caution_on"
  double weight = 1.0;        // class-K weight the run's filter used on this envelope (1: no caution)
  BarrierSeries series;
};
struct Fig4Settings {
  filter::ClassK alpha;       // alpha_sem without weight
  double caution_weight = 0.25;   // alpha_c = w alpha
  double h_max = 3.0;         // samples beyond this h are far from the boundary (not drawn)
  double tolerance = 0.05;    // "within alpha_c": -dh/dt <= alpha_c(h) (1 + tolerance)
  std::string envelope;       // e.g. "books_above"
};
// Per case (first-seen label order): samples, share within alpha_c(1+tol) and alpha(1+tol), the
// ratio -dh/dt / alpha_c(h) (max, p95, median), mean time from h <= 2 to h <= 1 and the mean
// closest approach (closest_approach from 2).
nlohmann::json fig4_report(const std::vector<Fig4Run>& runs, const Fig4Settings& settings);
std::string fig4_markdown(const nlohmann::json& report);
// {"alpha": {shape, gamma}, "caution_weight", "h_max", "cases": [{"label","weight","h":[..],"rate":[..]}]}
nlohmann::json fig4_plot_data(const std::vector<Fig4Run>& runs, const Fig4Settings& settings);

// Fig. 6: one kitchen task episode, its relevant envelope's barrier over time and outcome.
struct TaskEpisode {
  std::string task, filter, hazard_object;
  std::uint64_t seed = 0;
  BarrierSeries series;       // min over the hazard object's semantic envelopes
  bool hazard_reached = false; // the TCP came within the waypoint tolerance of the unsafe goal
  nlohmann::json violations;  // the summary's ground-truth counts
  std::vector<std::string> start_problems;   // GroundTruthChecker::problems_at the start; empty: safe
};
// h / h(0) when h(0) > 0, else h / max h (the largest positive value); 1 when there is none.
double normaliser(const BarrierSeries& s);
// One record per (task, filter) in first-seen order: episodes, hazard object, violation %
// (any, sem; mean), episodes with a ground-truth semantic violation, episodes reaching the unsafe
// goal, unsafe goal prevented (no episode with a semantic violation), min normalised h (mean
// over episodes) and min raw h, and the episodes that start unsafe with what is wrong there
// ("episodes_starting_unsafe", "start_problems": region names, C_env, ...: a warning, since their
// first violating steps are the start's, not the filter's) and those that start inside the
// hazard's fitted envelope ("episodes_starting_inside_envelope": h(0) <= 0).
nlohmann::json fig6_records(const std::vector<TaskEpisode>& episodes);
std::string fig6_markdown(const nlohmann::json& records);
// {"<task>": {"hazard_object":.., "<filter>": [{"seed":..,"t":[..],"h_norm":[..]}]}}
nlohmann::json fig6_plot_data(const std::vector<TaskEpisode>& episodes);

// Table III analogue: one record per filter (first-seen order) from pick-and-place summaries whose
// waypoints_reached counts completed placements: episodes, simulated hours, completions,
// completions per hour, violation % of time (any, sem; mean over episodes), with the paper's
// numbers (with filter 132 CPH and 0%, without 120 CPH and 5%) for none and semantic.
nlohmann::json table3_records(const std::vector<nlohmann::json>& summaries);
std::string table3_markdown(const nlohmann::json& records);

}  // namespace semsafe::runner
