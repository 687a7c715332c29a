// Runs a command producer (the safety filter, or anything that maps a joint state to a certified
// joint velocity) at its own rate beside the 1 kHz layer: reads the layer's newest state, calls the
// producer, and publishes the result, or the producer's failure (exception, non-finite output), so
// that the layer stops the arm with that cause.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include "robot/realtime/realtime_layer.h"

namespace semsafe::robot::realtime {

// Certified joint velocity (rad/s) for a measured state. May throw; may be slow.
using CommandProducer = std::function<Joints(const JointState&)>;

// The same thing as an interface, for producers with state of their own.
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  virtual Joints certify(const JointState& state) = 0;
};
CommandProducer producer_of(CommandSource& source);  // `source` must outlive the producer

class FilterRunner {
 public:
  // Paces itself on the layer clock at layer.config().filter_rate_hz. Does not start a thread.
  FilterRunner(RealtimeLayer& layer, CommandProducer producer);
  ~FilterRunner();  // stops the thread
  FilterRunner(const FilterRunner&) = delete;
  FilterRunner& operator=(const FilterRunner&) = delete;

  // Threaded use (the real robot): evaluates whenever the layer clock passes the next filter time.
  void start();
  void stop();

  // Synchronous use (simulation, tests; never together with start()): evaluates once for the
  // layer's newest state if a filter period is due (never before the layer's first tick). True if
  // it evaluated.
  bool poll();

  std::uint64_t evaluations() const { return evaluations_.load(std::memory_order_acquire); }
  std::uint64_t failures() const { return failures_.load(std::memory_order_acquire); }

 private:
  void evaluate(const JointState& state);
  void thread_main();

  RealtimeLayer& layer_;
  CommandProducer producer_;
  double period_s_;
  double next_due_s_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::atomic<std::uint64_t> evaluations_{0};
  std::atomic<std::uint64_t> failures_{0};
};

}  // namespace semsafe::robot::realtime
