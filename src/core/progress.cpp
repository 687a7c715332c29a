#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace semsafe::core {

Progress::Progress(int total, bool enabled, double min_interval_s)
    : total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0), min_interval_s_(min_interval_s) {}

int Progress::finished() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_;
}

void Progress::done(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++finished_;
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  const double elapsed_s = std::chrono::duration<double>(now - start_).count();
  const double eta_s = elapsed_s / finished_ * (total_ - finished_);
  if (tty_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * finished_ / total_ : kWidth;
    std::fprintf(stderr, "\r[%s%s] %d/%d  %.0f s elapsed, ETA %.0f s  ", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), finished_, total_, elapsed_s, eta_s);
    if (finished_ == total_) std::fprintf(stderr, "\n");
  } else {
    if (finished_ < total_ && std::chrono::duration<double>(now - last_line_).count() < min_interval_s_) return;
    last_line_ = now;
    std::fprintf(stderr, "[%d/%d] %s (ETA %.0f s)\n", finished_, total_, line.c_str(), eta_s);
  }
  std::fflush(stderr);
}

}  // namespace semsafe::core
