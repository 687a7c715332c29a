// The observers an episode attaches to the control loop (loop/control_loop.h): the ground-truth
// checker (simulation only), the statistics its summary reports, and the step log. Each sees every
// step; none changes what is sent.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench/runner/episode_log.h"
#include "bench/runner/violations.h"
#include "filter/safety_filter.h"
#include "loop/control_loop.h"
#include "robot/robot_backend.h"

namespace semsafe::runner {

// Checks each step's state against the true geometry and the dataset's context.
class GroundTruthObserver final : public loop::StepObserver {
 public:
  explicit GroundTruthObserver(GroundTruthChecker& checker) : checker_(checker) {}
  void on_step(const loop::StepRecord& r) override;
  const StepViolations& last() const { return last_; }
  const ViolationCounts& counts() const { return counts_; }
  // Closest approach of the TCP and the held object to a true unsafe region over the episode, m
  // (0: it entered one; +inf: the context has none).
  double closest_approach_m() const { return closest_m_; }

 private:
  GroundTruthChecker& checker_;
  StepViolations last_;
  ViolationCounts counts_;
  double closest_m_ = std::numeric_limits<double>::infinity();
};

// What an episode's summary reports: barrier minima of the reported filter, filter timings, the
// deviation |u_sent - u_cmd|, the TCP's angular speed, status counts, the first tracking fault and
// the time the operator finished its script.
class EpisodeStatsObserver final : public loop::StepObserver {
 public:
  // dt_s: the control period (the angular speed is the rotation per period).
  EpisodeStatsObserver(const filter::SafetyFilter& reported, const loop::Operator& op, double dt_s)
      : reported_(reported), op_(op), dt_s_(dt_s) {}
  void on_step(const loop::StepRecord& r) override;

  double last_angular_speed_rad_s() const { return omega_; }

  BarrierStats barriers;
  std::vector<double> solve_us, step_us, deviation, angular_speed;   // angular speed from step 1
  int relaxed = 0, safe_stops = 0, tracking_fault_steps = 0, operator_stops = 0;
  double tcp_path_m = 0;              // length of the TCP's path
  double tracking_fault_t_s = 0;      // backend clock of the first tracking-fault step
  double time_to_goal_s = -1;         // -1: the operator never finished

 private:
  const filter::SafetyFilter& reported_;
  const loop::Operator& op_;
  double dt_s_;
  Eigen::Matrix3d R_prev_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tcp_prev_ = Eigen::Vector3d::Zero();
  double omega_ = 0;
};

// steps.jsonl: one row per step with the state, the commands, the filter's report, every barrier
// of the reported filter, the tracking diagnostics, the simulated servos' diagnostics and the
// ground-truth violations; the first row carries the episode's warnings.
class StepLogObserver final : public loop::StepObserver {
 public:
  // truth and servo may be null (no ground truth; not the MuJoCo backend).
  StepLogObserver(const std::string& path, const filter::SafetyFilter& reported, const EpisodeStatsObserver& stats,
                  const GroundTruthObserver* truth, const robot::RobotBackend& backend,
                  std::vector<std::string> warnings);
  void on_step(const loop::StepRecord& r) override;
  void finish() { log_.finish(); }

 private:
  EpisodeLog log_;
  const filter::SafetyFilter& reported_;
  const EpisodeStatsObserver& stats_;
  const GroundTruthObserver* truth_;
  const robot::RobotBackend& backend_;
  std::vector<std::string> warnings_;
  double dt_s_;
  // The previous step's sent command, and the smallest sem/env h it would have produced with
  // perfect tracking (the barriers evaluated at q + u dt): the tracking diagnostics of issue 19.
  filter::Vector7d u_sent_prev_ = filter::Vector7d::Zero();
  double h_ideal_next_;
  std::vector<double> group_h_ideal_;
};

}  // namespace semsafe::runner
