// The one interface through which the arm is driven, in simulation or on the real FR3: read the
// joint state, send a joint-velocity command, wait for the next control tick. The filter and the
// episode runner see only this interface.
#pragma once

#include <array>
#include <string>

namespace semsafe::robot {

using Joints = std::array<double, 7>;

struct JointState {
  Joints q{};          // rad
  Joints dq{};         // rad/s
  double time_s = 0;   // backend clock since start
};

class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  virtual JointState read_state() const = 0;
  // Joint velocity command (rad/s), held until the next call. Non-finite entries are rejected
  // (std::invalid_argument) and the previous command is kept.
  virtual void send_velocity(const Joints& dq_cmd) = 0;
  // Blocks (real robot) or simulates (MuJoCo) until the next control tick.
  virtual void wait_for_tick() = 0;
  virtual double control_period_s() const = 0;
  virtual std::string name() const = 0;
};

}  // namespace semsafe::robot
