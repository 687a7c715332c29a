#include "robot/franka/franka_control.h"

namespace semsafe::robot::franka_glue {

JointState joint_state_from(const ::franka::RobotState& state, double time_s) {
  JointState s;
  s.q = state.q;
  s.dq = state.dq;
  s.time_s = time_s;
  return s;
}

::franka::JointVelocities ControlCallback::operator()(const ::franka::RobotState& state,
                                                      ::franka::Duration period) noexcept {
  if (!started_) {
    layer_.reset_command(state.dq_d);
    started_ = true;
  }
  // period is 0 on the first call and a multiple of 1 ms after (more than 1 ms if packets were
  // lost); the layer's clock follows it, while each sample's change is still limited per 1 ms.
  ::franka::JointVelocities out(layer_.tick(state.q, state.dq, period.toSec()));
  if (finish_requested_.load(std::memory_order_acquire) && layer_.stopped_at_rest()) {
    finished_.store(true, std::memory_order_release);
    return ::franka::MotionFinished(out);
  }
  return out;
}

}  // namespace semsafe::robot::franka_glue
