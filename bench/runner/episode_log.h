// The per-step log of an episode (JSON Lines, one object per control step, barrier values as
// flat keys "h_<kind>_<name>") and the statistics its summary reports. The log is streamed to
// DIR/steps.jsonl.partial and renamed into place by finish(), so an interrupted episode never
// leaves a log that looks complete.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace semsafe::runner {

class EpisodeLog {
 public:
  explicit EpisodeLog(const std::string& path);   // throws core::IoError
  ~EpisodeLog();                                   // removes the partial file if finish() was not called
  EpisodeLog(const EpisodeLog&) = delete;
  EpisodeLog& operator=(const EpisodeLog&) = delete;

  void write(const nlohmann::json& step);
  void finish();                                   // flush, fsync, rename into place

 private:
  std::string path_, partial_;
  std::FILE* file_ = nullptr;
};

// Running statistics for the summary: minimum of every named barrier, and percentiles.
class BarrierStats {
 public:
  void add(const std::string& name, double h);
  const std::map<std::string, double>& minima() const { return minima_; }
  // Minimum over barriers whose name starts with prefix ("h_sem_"); +inf if none.
  double min_with_prefix(const std::string& prefix) const;

 private:
  std::map<std::string, double> minima_;
};

struct Percentiles { double p50 = 0, p90 = 0, p99 = 0, max = 0; };
Percentiles percentiles(std::vector<double> values);
nlohmann::json to_json(const Percentiles& p);

}  // namespace semsafe::runner
