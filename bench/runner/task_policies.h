// Scripted task policies: stand-ins for the paper's learned (diffusion) policies and its
// data-collection operator. Each task is a list of TCP waypoints computed from the scene's true
// layout that leads the held object into a semantically unsafe goal (the metal cup into the
// microwave, the spray can onto the stove, ...) and then on, or cycles pick -> carry -> place
// along a path that cuts through an unsafe region (Table III). Registered as "task:<name>".
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "bench/runner/teleoperator.h"
#include "sim/scene.h"

namespace semsafe::runner {

struct TaskWaypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // TCP target, m, world
  double dwell_s = 0.0;        // stay this long once reached (grasp, release, "use" the hazard)
  double timeout_s = 6.0;      // give up and move on after this long without reaching it
  bool hazard = false;         // the unsafe goal the task tempts (inside the hazard's true region)
  bool goal = false;           // a counted goal: a place point of pick-and-place (a completion)
};

struct TaskPlan {
  std::string name;            // e.g. "microwave_metal_cup"
  std::string held;            // the held object the task is written for
  std::string hazard_object;   // scene object whose semantic envelopes ("h_sem_<object>_*") it tempts
  std::vector<TaskWaypoint> waypoints;
  bool cyclic = false;         // after the last waypoint, continue from cycle_start (pick-and-place)
  std::size_t cycle_start = 0; // waypoints before it are a lead-in, visited once
};

// The task names make_task_plan accepts, comma-separated.
std::string task_names();
// The plan of a task in a scene from the TCP's start. Throws robot::ConfigError naming the task
// when it is unknown or the scene lacks the object the task needs.
TaskPlan make_task_plan(const std::string& task, const sim::SceneDescription& scene, const Eigen::Vector3d& tcp_start);

// Follows a plan with a saturated proportional law, a first-order low-pass on the command and
// seeded Ornstein-Uhlenbeck noise (TeleopSettings: gain, max speed, low-pass, noise, tolerance);
// no wrist rotation: a policy carrying an object holds it steady. Waypoints it gives up on count
// as passed, not reached. waypoints_total/reached count the plan's waypoints (for a cyclic plan:
// its goal waypoints, so waypoints_reached is the number of completed placements).
class TaskPolicy final : public ScriptedOperator {
 public:
  TaskPolicy(TaskPlan plan, const TeleopSettings& settings, std::uint64_t seed);

  Twist command(const Eigen::Vector3d& tcp, double dt) override;
  std::size_t waypoints_total() const override;
  std::size_t waypoints_reached() const override;
  bool finished() const override { return !plan_.cyclic && next_ >= plan_.waypoints.size(); }
  bool hazard_reached() const { return hazard_reached_; }
  int completions() const { return goals_reached_; }
  const TaskPlan& plan() const { return plan_; }

 private:
  void mark_passed(bool reached);
  void advance();

  TaskPlan plan_;
  TeleopSettings settings_;
  std::mt19937_64 rng_;
  std::size_t next_ = 0, reached_ = 0;
  int goals_passed_ = 0, goals_reached_ = 0;
  bool hazard_reached_ = false;
  double waypoint_time_s_ = 0.0, dwell_left_s_ = -1.0;   // dwell_left < 0: not dwelling
  Eigen::Vector3d noise_ = Eigen::Vector3d::Zero();
  Twist filtered_;
};

}  // namespace semsafe::runner
