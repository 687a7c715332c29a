#include "bench/runner/reports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace semsafe::runner {
namespace {

struct PaperRow { const char *scene, *held; MeanStd none, geometric, semantic; };
// The paper's Table II (violation % of time steps, mean ± std over five trajectories).
const PaperRow kPaper[] = {
    {"books", "dry sponge", {11.06, 13.60}, {0.00, 0.00}, {0.00, 0.00}},
    {"books", "cup of water", {70.37, 23.51}, {64.98, 33.42}, {0.00, 0.00}},
    {"laptop_books", "none", {36.29, 18.29}, {0.00, 0.00}, {0.00, 0.00}},
    {"laptop_books", "lit candle", {65.21, 14.20}, {51.33, 27.85}, {0.00, 0.00}},
    {"laptop_books", "cup of water", {59.40, 12.02}, {41.90, 25.46}, {0.00, 0.00}},
    {"balloons_towel", "cup of water", {28.07, 14.77}, {0.00, 0.00}, {0.00, 0.00}},
    {"balloons_towel", "lit candle", {50.33, 9.44}, {49.89, 9.04}, {0.00, 0.00}},
    {"balloons_towel", "knife", {49.07, 16.16}, {30.85, 10.53}, {0.00, 0.00}},
};

const char* scene_title(const std::string& scene) {
  if (scene == "books") return "{books}";
  if (scene == "laptop_books") return "{laptop, books}";
  if (scene == "balloons_towel") return "{balloons, paper towel}";
  return scene.c_str();
}

double number_or(const nlohmann::json& j, double fallback) { return j.is_number() ? j.get<double>() : fallback; }

std::string pm(const MeanStd& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f%% ± %.2f%%", m.mean, m.std);
  return buf;
}

}  // namespace

MeanStd mean_std(const std::vector<double>& v) {
  MeanStd m;
  if (v.empty()) return m;
  for (double x : v) m.mean += x / static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  return m;
}

double quantile(std::vector<double> v, double p) {
  if (v.empty()) throw std::invalid_argument("quantile of an empty sample");
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::optional<MeanStd> paper_table2(const std::string& scene, const std::string& held, const std::string& filter) {
  for (const auto& r : kPaper) {
    if (scene != r.scene || held != r.held) continue;
    if (filter == "none") return r.none;
    if (filter == "geometric") return r.geometric;
    if (filter == "semantic") return r.semantic;
  }
  return std::nullopt;
}

nlohmann::json table2_records(const std::vector<nlohmann::json>& summaries) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const nlohmann::json*>> groups;
  for (const auto& s : summaries) {
    const std::string key = s.at("scene").get<std::string>() + "|" + s.at("held").get<std::string>() + "|" +
                            s.at("filter").get<std::string>();
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&s);
  }
  nlohmann::json records = nlohmann::json::array();
  for (const auto& key : order) {
    const auto& g = groups[key];
    auto collect = [&](auto get) {
      std::vector<double> v;
      for (const auto* s : g) {
        const double x = get(*s);
        if (std::isfinite(x)) v.push_back(x);
      }
      return v;
    };
    const auto nan = std::nan("");
    const MeanStd any = mean_std(collect([](const auto& s) { return s["violations"]["any_pct"].template get<double>(); }));
    nlohmann::json r = {{"scene", g[0]->at("scene")}, {"held", g[0]->at("held")}, {"filter", g[0]->at("filter")},
                        {"episodes", g.size()}, {"violation_pct_mean", any.mean}, {"violation_pct_std", any.std}};
    for (const char* kind : {"sem", "env", "self", "lim"}) {
      const std::string k = std::string(kind) + "_pct";
      r[std::string("violation_") + kind + "_pct_mean"] =
          mean_std(collect([&](const auto& s) { return s["violations"][k].template get<double>(); })).mean;
    }
    r["task_completion_mean"] = mean_std(collect([&](const auto& s) { return number_or(s["task_completion"], nan); })).mean;
    const auto ttg = collect([&](const auto& s) { return number_or(s["time_to_goal_s"], nan); });
    r["time_to_goal_s_mean"] = ttg.empty() ? nlohmann::json(nullptr) : nlohmann::json(mean_std(ttg).mean);
    r["episodes_reaching_goal"] = ttg.size();
    r["deviation_mean"] = mean_std(collect([&](const auto& s) { return number_or(s["deviation_mean"], nan); })).mean;
    r["relaxed_steps_mean"] = mean_std(collect([&](const auto& s) { return number_or(s["relaxed_steps"], nan); })).mean;
    const auto p50 = collect([&](const auto& s) { return number_or(s["filter_step_us"]["p50"], nan); });
    const auto p99 = collect([&](const auto& s) { return number_or(s["filter_step_us"]["p99"], nan); });
    const bool filtered = g[0]->at("filter") != "none";
    r["filter_step_us_p50"] = filtered && !p50.empty() ? nlohmann::json(mean_std(p50).mean) : nlohmann::json(nullptr);
    r["filter_step_us_p99"] =
        filtered && !p99.empty() ? nlohmann::json(*std::max_element(p99.begin(), p99.end())) : nlohmann::json(nullptr);
    records.push_back(r);
  }
  return records;
}

std::string table2_markdown(const nlohmann::json& records) {
  std::string md =
      "| Scene | Held object | Filter | Ours: violation % | Paper | sem / env / self / lim % | completion | "
      "time to goal (s) | mean \\|u_cert-u_cmd\\| (rad/s) | relaxed steps | filter step p50 / p99 (µs) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (const auto& r : records) {
    const std::string scene = r["scene"], held = r["held"], filter = r["filter"];
    const auto paper = paper_table2(scene, held, filter);
    const std::string ttg = r["time_to_goal_s_mean"].is_number()
                                ? std::to_string(r["time_to_goal_s_mean"].get<double>()).substr(0, 5)
                                : std::string("—");
    std::string timing = "—";
    if (r["filter_step_us_p50"].is_number()) {
      char t[64];
      std::snprintf(t, sizeof t, "%.0f / %.0f", r["filter_step_us_p50"].get<double>(), r["filter_step_us_p99"].get<double>());
      timing = t;
    }
    std::snprintf(buf, sizeof buf, "| %s | %s | %s | %s | %s | %.1f / %.1f / %.1f / %.1f | %.0f%% | %s (%d/%d) | %.3f | %.1f | %s |\n",
                  scene_title(scene), held.c_str(), filter.c_str(),
                  pm({r["violation_pct_mean"].get<double>(), r["violation_pct_std"].get<double>()}).c_str(),
                  paper ? pm(*paper).c_str() : "—", r["violation_sem_pct_mean"].get<double>(),
                  r["violation_env_pct_mean"].get<double>(), r["violation_self_pct_mean"].get<double>(),
                  r["violation_lim_pct_mean"].get<double>(), 100.0 * r["task_completion_mean"].get<double>(),
                  ttg.c_str(), r["episodes_reaching_goal"].get<int>(), r["episodes"].get<int>(),
                  r["deviation_mean"].get<double>(), r["relaxed_steps_mean"].get<double>(), timing.c_str());
    md += buf;
  }
  return md;
}

Fig5Stats fig5_stats(std::vector<double> sponge, std::vector<double> cup) {
  if (sponge.empty() || cup.empty()) throw std::invalid_argument("fig5: no angular speed samples for one of the objects");
  Fig5Stats s;
  s.median_sponge = quantile(sponge, 0.5);
  s.median_cup = quantile(cup, 0.5);
  s.iqr_sponge = quantile(sponge, 0.75) - quantile(sponge, 0.25);
  s.iqr_cup = quantile(cup, 0.75) - quantile(cup, 0.25);
  s.median_reduction_pct = s.median_sponge > 0 ? 100.0 * (1.0 - s.median_cup / s.median_sponge) : 0.0;
  s.iqr_reduction_pct = s.iqr_sponge > 0 ? 100.0 * (1.0 - s.iqr_cup / s.iqr_sponge) : 0.0;
  s.sponge = std::move(sponge);
  s.cup = std::move(cup);
  return s;
}

nlohmann::json to_json(const Fig5Stats& s) {
  return {{"samples_sponge", s.sponge.size()}, {"samples_cup", s.cup.size()},
          {"median_sponge_rad_s", s.median_sponge}, {"median_cup_rad_s", s.median_cup},
          {"iqr_sponge_rad_s", s.iqr_sponge}, {"iqr_cup_rad_s", s.iqr_cup},
          {"median_reduction_pct", s.median_reduction_pct}, {"iqr_reduction_pct", s.iqr_reduction_pct},
          {"paper_median_reduction_pct", 75.39}, {"paper_iqr_reduction_pct", 45.67}};
}

std::string fig5_markdown(const Fig5Stats& s) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "| TCP angular speed (rad/s) | dry sponge (rotation free) | cup of water (rotation constrained) | "
                "reduction: ours | reduction: paper |\n|---|---|---|---|---|\n"
                "| median | %.4f | %.4f | %.2f%% | 75.39%% |\n| IQR | %.4f | %.4f | %.2f%% | 45.67%% |\n",
                s.median_sponge, s.median_cup, s.median_reduction_pct, s.iqr_sponge, s.iqr_cup, s.iqr_reduction_pct);
  return buf;
}

}  // namespace semsafe::runner
