// The libfranka control callback: runs the real-time layer once per 1 ms robot packet, turning the
// robot state into the layer's input and its output into franka::JointVelocities. Kept apart from
// the backend so that it can be exercised with hand-made robot states, without a robot.
#pragma once

#include <atomic>

#include <franka/control_types.h>
#include <franka/duration.h>
#include <franka/robot_state.h>

#include "robot/realtime/realtime_layer.h"

namespace semsafe::robot::franka_glue {

// The state the filter side sees: q and dq from the robot, time on the layer clock.
JointState joint_state_from(const ::franka::RobotState& state, double time_s);

class ControlCallback {
 public:
  explicit ControlCallback(realtime::RealtimeLayer& layer) : layer_(layer) {}

  // Called by franka::Robot::control at 1 kHz. Allocation-free. On the first call the layer starts
  // from the robot's last commanded velocity (dq_d), so the first sample is continuous.
  ::franka::JointVelocities operator()(const ::franka::RobotState& state, ::franka::Duration period) noexcept;

  // Ends the motion (franka::MotionFinished) at the first sample where the layer has stopped the arm
  // at rest after request_finish(); the layer is asked to stop too. Any thread.
  void request_finish() {
    finish_requested_.store(true, std::memory_order_release);
    layer_.request_stop();
  }
  bool finished() const { return finished_.load(std::memory_order_acquire); }

 private:
  realtime::RealtimeLayer& layer_;
  bool started_ = false;
  std::atomic<bool> finish_requested_{false};
  std::atomic<bool> finished_{false};
};

}  // namespace semsafe::robot::franka_glue
