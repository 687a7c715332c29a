#include "robot/realtime/log_writer.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace semsafe::robot::realtime {

std::string format_log_event(const LogEvent& e) {
  double speed = 0;
  for (double v : e.velocity) speed = std::max(speed, std::abs(v));
  char line[320];
  const char* what = e.kind == LogKind::kStop        ? "stop"
                     : e.kind == LogKind::kRearmed   ? "rearmed"
                     : e.kind == LogKind::kDropped   ? "log"
                                                     : "first certified command";
  int n = std::snprintf(line, sizeof line, "t=%.3f s %s", e.time_s, what);
  if (e.kind == LogKind::kStop) n += std::snprintf(line + n, sizeof line - n, ": %s", stop_cause_name(e.cause));
  if (e.message[0]) n += std::snprintf(line + n, sizeof line - n, " (%s)", e.message);
  if (e.command_age_s >= 0) n += std::snprintf(line + n, sizeof line - n, "; command age %.3f s", e.command_age_s);
  std::snprintf(line + n, sizeof line - n, "; max |dq_cmd| %.3f rad/s", speed);
  return line;
}

LogWriter::LogWriter(LogRing& ring, Sink sink, double poll_s) : ring_(ring), sink_(std::move(sink)) {
  thread_ = std::thread([this, poll_s] { thread_main(poll_s); });
}

LogWriter::~LogWriter() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void LogWriter::drain() {
  LogEvent e;
  while (ring_.try_pop(e)) {
    sink_(e, format_log_event(e));
    written_.fetch_add(1, std::memory_order_acq_rel);
  }
  const std::uint64_t drops = ring_.dropped();
  if (drops != reported_drops_.load(std::memory_order_relaxed)) {
    LogEvent note;
    note.kind = LogKind::kDropped;
    note.command_age_s = -1;
    std::snprintf(note.message, kMessageChars, "%llu log events dropped: ring full",
                  static_cast<unsigned long long>(drops));
    sink_(note, format_log_event(note));
    reported_drops_.store(drops, std::memory_order_release);
  }
}

void LogWriter::thread_main(double poll_s) {
  const auto period = std::chrono::duration<double>(poll_s);
  while (running_.load(std::memory_order_acquire)) {
    drain();
    std::this_thread::sleep_for(period);
  }
  drain();
}

}  // namespace semsafe::robot::realtime
