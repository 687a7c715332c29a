#include "robot/realtime/shaped_backend.h"

#include <cmath>
#include <stdexcept>

#include "robot/backend_config.h"

namespace semsafe::robot::realtime {

ShapedBackend::ShapedBackend(std::unique_ptr<RobotBackend> inner, const RealtimeConfig& config)
    : inner_(std::move(inner)) {
  if (!inner_) throw ConfigError("robot realtime: no inner backend");
  if (std::abs(inner_->control_period_s() - kSamplePeriodS) > 1e-9)
    throw ConfigError("robot realtime: the inner backend must tick at 1 kHz (control_rate_hz = 1000), not every " +
                      std::to_string(inner_->control_period_s()) + " s");
  layer_ = std::make_unique<RealtimeLayer>(config);
  const JointState s = inner_->read_state();
  layer_->reset_command(s.dq);
  // Prime the layer's state so that read_state() before the first tick is the real state.
  layer_->tick(s.q, s.dq, 0.0);
  inner_->send_velocity(layer_->shaper().velocity());
}

JointState ShapedBackend::read_state() const {
  last_read_ = layer_->latest_state();
  have_read_ = true;
  return last_read_;
}

void ShapedBackend::send_velocity(const Joints& dq_cmd) {
  const double stamp = have_read_ ? last_read_.time_s : layer_->now_s();
  layer_->publish(dq_cmd, stamp);
  for (double v : dq_cmd)
    if (!std::isfinite(v)) throw std::invalid_argument("send_velocity: non-finite joint velocity command (arm stopping)");
}

void ShapedBackend::run_sample() {
  inner_->wait_for_tick();
  const JointState s = inner_->read_state();
  inner_->send_velocity(layer_->tick(s.q, s.dq, kSamplePeriodS));
}

void ShapedBackend::wait_for_tick() {
  ++ticks_;
  const double until = ticks_ * control_period_s();
  while (layer_->now_s() < until - 0.5 * kSamplePeriodS) run_sample();
}

}  // namespace semsafe::robot::realtime
