// A simulated FR3 episode that an outside program steps one command at a time (the Python
// bindings' Sim, a Gymnasium-style environment): the world an episode of `semsafe run` would have
// (bench/runner/episode_world.h: scene, held object, envelopes, context, MuJoCo backend, filters,
// ground truth) driven by the one control loop (loop::ControlLoop), with each resulting state
// judged against the ground truth. reset(seed) rebuilds the world, so equal seeds and equal
// commands give equal trajectories.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bench/runner/episode.h"
#include "bench/runner/episode_world.h"
#include "bench/runner/violations.h"
#include "loop/control_loop.h"

namespace semsafe::runner {

// One state of the episode, after reset() or after a step.
struct SimObservation {
  int step = 0;                          // control steps taken
  double t_s = 0;                        // simulated time
  filter::Vector7d q = filter::Vector7d::Zero(), dq = filter::Vector7d::Zero();
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();
  Eigen::Quaterniond tcp_quat = Eigen::Quaterniond::Identity();   // world <- TCP
  std::vector<double> h;                 // exact smallest h per group (group_names()) at q
  StepViolations violations;             // of this state against the true geometry and context
};

// What became of the last command (empty after reset()).
struct SimStepInfo {
  loop::StepStatus status = loop::StepStatus::kUnfiltered;
  std::string reason;                    // why not certified, or why stopping
  filter::Vector7d u_cmd = filter::Vector7d::Zero();    // uncertified joint velocity (after diff IK)
  filter::Vector7d u_sent = filter::Vector7d::Zero();   // what the arm received
  double slack_sem = 0, slack_env = 0;
  double compute_us = 0;                 // IK + filter + monitor of this step, wall clock
};

// An outside caller's episode: a run configuration (file or JSON, as `semsafe run --config`) under
// the arguments given explicitly (unset ones keep the configuration's value or the default).
struct SimArguments {
  std::string scene = "laptop_books";
  std::string held = "cup of water";
  std::string filter = "semantic";       // none, geometric, semantic
  bool monitor = false;
  std::uint64_t seed = 1;
  std::optional<int> steps;              // the episode length (default 1350: 30 s at 45 Hz)
  // "" (the pipeline's), "ground_truth" or "synthesised" (that source), a context file or JSON text.
  std::string context;
  std::string config_path;               // a run configuration file
  nlohmann::json config = nullptr;       // or the same as JSON; not both
  std::string cases_dir;                 // where perceived maps and synthesised contexts are kept
};

// What a SimSession is made from: the episode's configuration, and the caller's context if any.
struct SimSetup {
  EpisodeConfig config;
  std::optional<context::SemanticContext> context;   // in place of the pipeline's
  std::string context_where = "context";             // names it in messages
  std::string cases_dir;
};
// Throws robot::ConfigError naming the bad argument or configuration field, ContextError for a bad context.
SimSetup sim_setup(const SimArguments& args);

class SimSession {
 public:
  // config: scene, held object, filter, monitor, steps (the episode length), robot, pipeline,
  // filter settings, ... as for `semsafe run`; config.seed is the first episode's seed. A context
  // of the caller's is matched to each episode's scene as a --context file is. Builds the world at
  // once, so bad input fails here. cases_dir: where perceived maps and synthesised contexts are
  // kept (required only when the pipeline makes them).
  explicit SimSession(SimSetup setup);
  ~SimSession();

  // Starts an episode with this seed (placement and all seeded noise), or the last one.
  const SimObservation& reset(std::optional<std::uint64_t> seed = std::nullopt);
  // One control step: a TCP twist (m/s, rad/s, world frame) through diff IK, or joint velocities.
  // Throws std::invalid_argument for non-finite values and std::logic_error once done() (reset()).
  const SimObservation& step(const loop::Twist& twist);
  const SimObservation& step_joint_velocity(const filter::Vector7d& dq_rad_s);

  const SimObservation& observation() const { return obs_; }
  const SimStepInfo& info() const { return info_; }
  bool done() const;                     // the episode's steps are taken
  int steps_done() const;
  int episode_steps() const { return config_.steps; }
  std::uint64_t seed() const { return config_.seed; }
  double control_period_s() const;

  const std::vector<std::string>& group_names() const;
  const sim::SceneDescription& scene() const;
  const context::SemanticContext& context() const;
  const std::vector<std::string>& warnings() const;
  const ViolationCounts& violation_counts() const { return counts_; }   // over this episode's states
  loop::LoopTiming timing() const;
  const EpisodeConfig& config() const { return config_; }

 private:
  void build();
  const EpisodeWorld& world() const;   // throws after a failed reset
  const SimObservation& step_command(const loop::Command& command);
  void observe();

  EpisodeConfig config_;
  std::string cases_dir_;
  std::optional<context::SemanticContext> given_context_;
  std::string context_where_;
  std::optional<CaseInputs> inputs_;     // the world's, when the context is the caller's
  std::unique_ptr<EpisodeWorld> world_;
  std::unique_ptr<loop::ControlLoop> loop_;
  bool fresh_ = false;                   // world built and not yet stepped
  SimObservation obs_;
  SimStepInfo info_;
  ViolationCounts counts_;
  mutable std::mutex mutex_;
};

}  // namespace semsafe::runner
