#include "bench/runner/episode_log.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/io.h"

namespace semsafe::runner {

// Named like core::write_file_atomic's temporaries, so that the next run removes one a killed run left.
EpisodeLog::EpisodeLog(const std::string& path) : path_(path), partial_(path + ".tmp." + std::to_string(::getpid())) {
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw core::IoError(partial_ + ": cannot open for writing");
}

EpisodeLog::~EpisodeLog() {
  if (file_) {
    std::fclose(file_);
    std::remove(partial_.c_str());
  }
}

void EpisodeLog::write(const nlohmann::json& step) {
  const std::string line = step.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) throw core::IoError(partial_ + ": write failed");
}

void EpisodeLog::finish() {
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok || std::rename(partial_.c_str(), path_.c_str()) != 0) {
    std::remove(partial_.c_str());
    throw core::IoError(path_ + ": cannot finish the step log");
  }
}

void BarrierStats::add(const std::string& name, double h) {
  auto [it, inserted] = minima_.emplace(name, h);
  if (!inserted) it->second = std::min(it->second, h);
}

double BarrierStats::min_with_prefix(const std::string& prefix) const {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& [name, h] : minima_)
    if (name.rfind(prefix, 0) == 0) m = std::min(m, h);
  return m;
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1) + 0.5)))]; };
  p.p50 = at(0.5);
  p.p90 = at(0.9);
  p.p99 = at(0.99);
  p.max = v.back();
  return p;
}

nlohmann::json to_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}};
}

}  // namespace semsafe::runner
