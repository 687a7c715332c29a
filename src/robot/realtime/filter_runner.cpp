#include "robot/realtime/filter_runner.h"

#include <chrono>
#include <exception>

namespace semsafe::robot::realtime {

CommandProducer producer_of(CommandSource& source) {
  return [&source](const JointState& s) { return source.certify(s); };
}

FilterRunner::FilterRunner(RealtimeLayer& layer, CommandProducer producer)
    : layer_(layer), producer_(std::move(producer)), period_s_(1.0 / layer.config().filter_rate_hz) {}

FilterRunner::~FilterRunner() { stop(); }

void FilterRunner::evaluate(const JointState& state) {
  try {
    const Joints u = producer_(state);
    layer_.publish(u, state.time_s);  // non-finite output becomes a kNonFiniteCommand fault there
  } catch (const std::exception& e) {
    failures_.fetch_add(1, std::memory_order_acq_rel);
    layer_.publish_fault(StopCause::kFilterException, state.time_s, e.what());
  } catch (...) {
    failures_.fetch_add(1, std::memory_order_acq_rel);
    layer_.publish_fault(StopCause::kFilterException, state.time_s, "non-standard exception");
  }
  evaluations_.fetch_add(1, std::memory_order_acq_rel);
}

bool FilterRunner::poll() {
  if (!layer_.has_state()) return false;  // no measured state yet: nothing to certify
  const JointState s = layer_.latest_state();
  // Half a sample of tolerance so that a rate dividing 1 kHz lands on its ticks despite rounding.
  if (s.time_s + 0.5e-3 < next_due_s_) return false;
  evaluate(s);
  next_due_s_ += period_s_;
  if (next_due_s_ <= s.time_s) next_due_s_ = s.time_s + period_s_;  // overran: skip, do not burst
  return true;
}

void FilterRunner::thread_main() {
  while (running_.load(std::memory_order_acquire)) {
    if (!poll()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void FilterRunner::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { thread_main(); });
}

void FilterRunner::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

}  // namespace semsafe::robot::realtime
