// The simulated FR3: MuJoCo physics at physics_rate_hz; joint-velocity commands are tracked by the
// model's PD servos (position reference integrated from the command, velocity feed-forward) with
// gravity and Coriolis compensation, as the FR3's joint velocity interface does.
#pragma once

#include <mujoco/mujoco.h>

#include "robot/backend_config.h"
#include "sim/sim_model.h"

namespace semsafe::robot {

class MujocoBackend final : public RobotBackend {
 public:
  // Copies the model (to set the timestep) and resets to config.initial_pose. Throws ConfigError.
  MujocoBackend(const sim::SimModel& sim, const BackendConfig& config);
  ~MujocoBackend() override;

  JointState read_state() const override;
  void send_velocity(const Joints& dq_cmd) override;
  void wait_for_tick() override;
  double control_period_s() const override { return steps_per_tick_ * model_->opt.timestep; }
  std::string name() const override { return "mujoco"; }

  // Simulation-only access for rendering, logging and ground-truth checks.
  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }
  const sim::SimModel& sim() const { return sim_; }
  int steps_per_tick() const { return steps_per_tick_; }
  // Puts the arm at q with zero velocity (tests and episode starts).
  void reset(const Joints& q);

 private:
  void physics_step();

  const sim::SimModel& sim_;
  BackendConfig config_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int steps_per_tick_ = 1;
  Joints command_{};
  Joints q_ref_{};
  Joints feedforward_gain_{};   // kv / kp per joint, read from the actuators
  int gripper_actuator_ = -1;
};

}  // namespace semsafe::robot
