// A scripted teleoperator: Cartesian waypoints that cross a scene's unsafe regions on purpose
// (above, beside and below its objects), turned into end-effector twists by a saturated
// proportional law, low-pass filtered like the paper's teleoperation interface, with seeded noise
// and wrist-rotation commands.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

#include "loop/control_loop.h"
#include "sim/scene.h"

namespace semsafe::runner {

using Twist = loop::Twist;

struct TeleopSettings {
  double gain_per_s = 2.0;            // twist = gain * (waypoint - tcp), then saturated
  double max_speed_m_s = 0.25;
  double lowpass_tau_s = 0.15;        // first-order filter on the command, as the paper's interface
  double noise_m_s = 0.03;            // Ornstein-Uhlenbeck velocity noise (std. dev.)
  double noise_tau_s = 0.5;
  double rotation_rate_rad_s = 0.6;   // amplitude of the operator's wrist-rotation commands
  double rotation_period_s = 3.0;
  double waypoint_tolerance_m = 0.03;
  double waypoint_timeout_s = 5.0;   // an operator blocked by the filter gives up and moves on
};

// Waypoints for a scene from the TCP's start position: for each non-support object, in a seeded
// order, a point above it (through its "above" region), one beside it at mid height, and for an
// object floating above the table, one below it; each jittered by a few centimetres and kept in
// the FR3's comfortable workspace. Ends back near the start.
std::vector<Eigen::Vector3d> crossing_waypoints(const sim::SceneDescription& scene, const Eigen::Vector3d& start,
                                                std::uint64_t seed);

// A scripted operator of the control loop: a twist per control step from the current TCP position
// alone. finished(): past its last waypoint (reached or given up).
class ScriptedOperator : public loop::Operator {
 public:
  using loop::Operator::command;
  loop::Command command(const loop::Observation& obs, double dt) final {
    return loop::Command::of_twist(command(obs.tcp, dt));
  }
  virtual Twist command(const Eigen::Vector3d& tcp, double dt) = 0;
};

class ScriptedTeleoperator final : public ScriptedOperator {
 public:
  ScriptedTeleoperator(std::vector<Eigen::Vector3d> waypoints, const TeleopSettings& settings, std::uint64_t seed);

  // The twist for this control step, given the current TCP position; dt is the control period.
  Twist command(const Eigen::Vector3d& tcp, double dt) override;
  bool done() const { return next_ >= waypoints_.size(); }
  bool finished() const override { return done(); }
  std::size_t waypoints_total() const override { return waypoints_.size(); }
  std::size_t waypoints_reached() const override { return reached_; }   // within tolerance, not timed out
  const std::vector<Eigen::Vector3d>& waypoints() const { return waypoints_; }

 private:
  std::vector<Eigen::Vector3d> waypoints_;
  TeleopSettings settings_;
  std::mt19937_64 rng_;
  std::size_t next_ = 0, reached_ = 0;
  double waypoint_time_s_ = 0.0;
  double time_s_ = 0.0;
  double rotation_phase_ = 0.0;
  Eigen::Vector3d rotation_axis_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d noise_ = Eigen::Vector3d::Zero();
  Twist filtered_;
};

// Random and adversarial commands for invariance tests: segments of 0.3 to 1.5 s, each either a
// random direction or a dash straight at a random object (at, above or below it), at up to
// max_speed, with random wrist rotation; no low-pass filter, so commands change abruptly.
class AdversarialOperator final : public ScriptedOperator {
 public:
  AdversarialOperator(const sim::SceneDescription& scene, double max_speed_m_s, double max_rotation_rad_s,
                      std::uint64_t seed);
  Twist command(const Eigen::Vector3d& tcp, double dt) override;

 private:
  void new_segment(const Eigen::Vector3d& tcp);

  std::vector<Eigen::Vector3d> targets_;
  double max_speed_, max_rotation_;
  std::mt19937_64 rng_;
  double remaining_s_ = 0.0;
  bool aiming_ = false;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Twist current_;
};

}  // namespace semsafe::runner
