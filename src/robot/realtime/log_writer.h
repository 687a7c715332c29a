// The I/O end of the real-time layer's log: a thread that drains the layer's lock-free ring and
// hands each event, formatted, to a sink (a file, spdlog), so that the 1 kHz loop never writes.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "robot/realtime/realtime_layer.h"

namespace semsafe::robot::realtime {

// One line: "t=1.234 s stop: stale certified command (watchdog); command age 0.051 s; |dq| ...".
std::string format_log_event(const LogEvent& event);

class LogWriter {
 public:
  using Sink = std::function<void(const LogEvent& event, const std::string& line)>;
  // Starts the thread; it polls every poll_s seconds.
  LogWriter(LogRing& ring, Sink sink, double poll_s = 0.005);
  ~LogWriter();  // drains what is left, then joins
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  std::uint64_t written() const { return written_.load(std::memory_order_acquire); }
  // Drops reported so far (the ring counts them; each new count is also sent to the sink).
  std::uint64_t reported_drops() const { return reported_drops_.load(std::memory_order_acquire); }

 private:
  void drain();
  void thread_main(double poll_s);

  LogRing& ring_;
  Sink sink_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> reported_drops_{0};
  std::thread thread_;
};

}  // namespace semsafe::robot::realtime
