// A tick-based backend at the filter's rate over a 1 kHz backend, with the real-time layer in
// between: the simulated counterpart of the franka backend. Each wait_for_tick() runs the 1 ms
// samples of one filter period through the layer (in the caller's thread, deterministically), so
// a run in MuJoCo at control_rate_hz = 1000 sees the same interpolation, shaping and watchdog as
// the real arm.
#pragma once

#include <memory>
#include <string>

#include "robot/realtime/realtime_layer.h"
#include "robot/robot_backend.h"

namespace semsafe::robot::realtime {

class ShapedBackend final : public RobotBackend {
 public:
  // `inner` must tick at 1 ms (ConfigError otherwise); config.filter_rate_hz is this backend's rate.
  ShapedBackend(std::unique_ptr<RobotBackend> inner, const RealtimeConfig& config);

  // The newest state seen by the layer (time_s on the layer clock).
  JointState read_state() const override;
  // Certifies dq_cmd as computed from the last read_state(). Non-finite entries throw
  // std::invalid_argument and stop the arm (stricter than "previous command kept": the real arm
  // must not carry on with an old command after its filter produced garbage).
  void send_velocity(const Joints& dq_cmd) override;
  // Runs the 1 ms samples until the layer clock reaches the next filter period.
  void wait_for_tick() override;
  double control_period_s() const override { return 1.0 / layer_->config().filter_rate_hz; }
  std::string name() const override { return inner_->name() + "+realtime"; }

  RealtimeLayer& layer() { return *layer_; }
  RobotBackend& inner() { return *inner_; }
  // Runs one 1 ms sample (tests that interleave their own producer).
  void run_sample();

 private:
  std::unique_ptr<RobotBackend> inner_;
  std::unique_ptr<RealtimeLayer> layer_;
  mutable JointState last_read_{};
  mutable bool have_read_ = false;
  long ticks_ = 0;
};

}  // namespace semsafe::robot::realtime
