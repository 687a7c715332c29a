// A progress line with elapsed time and ETA for long commands (bench, render, map), on stderr so
// that stdout keeps only results. On a terminal it redraws one bar; otherwise (a log file, CI) it
// prints a line per finished item.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace semsafe::core {

class Progress {
 public:
  // `total` items; nothing is printed when `enabled` is false. Off a terminal, a line is printed
  // for the last item and for others at most every `min_interval_s` (0: for each).
  Progress(int total, bool enabled, double min_interval_s = 0.0);
  // One more item finished; `line` says which (printed when stderr is not a terminal). Thread-safe.
  void done(const std::string& line);
  int finished() const;

 private:
  using Clock = std::chrono::steady_clock;
  int total_, finished_ = 0;
  bool enabled_, tty_;
  double min_interval_s_;
  Clock::time_point start_ = Clock::now(), last_line_ = start_;
  mutable std::mutex mutex_;
};

}  // namespace semsafe::core
