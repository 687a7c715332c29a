// The one control loop of the paper's Fig. 2: an uncertified command from an operator (a person
// through a device or a socket, a scripted operator, a learned policy) -> differential IK -> the
// safety filter -> the robot backend, at the backend's control rate. Everything else attaches:
// observers see every step (step log, ground-truth checker, video, statistics), the operator is
// told what became of its command. The loop knows nothing of benchmarks, scenes or ground truth.
//
// Per step: read the joint state, ask the operator, map a twist through diff IK (a joint-velocity
// command skips it), certify with the acting filter (none: sent as commanded; monitor: certified
// but not sent), judge the last tick with the tracking monitor (filter/tracking_monitor.h; a
// departure latches a stop), send, wait for the next tick. An operator that asks to stop, or a
// tripped monitor, makes the loop decelerate the last command to zero within fr3::kDdqMax; the
// stop ramp still passes through the filter, so even stopping is certified.
// Timing: the loop's compute time of each step (IK + filter + monitor; the operator's time is
// measured apart) against the control period (a "late" step), and the backend's own tick interval against the period (a "missed deadline": the
// real arm's clock moved on by more than 1.5 periods). Both go into LoopTiming and the record.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "filter/diff_ik.h"
#include "filter/safety_filter.h"
#include "filter/tracking_monitor.h"
#include "robot/robot_backend.h"

namespace semsafe::loop {

using filter::Vector7d;

struct Twist {
  Eigen::Vector3d linear = Eigen::Vector3d::Zero();    // m/s, world frame
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();   // rad/s, world frame
};

// What an operator asks for at one step.
struct Command {
  enum class Kind : std::uint8_t {
    kTwist,           // TCP twist, through differential IK
    kJointVelocity,   // rad/s, straight to the filter
    kStop,            // decelerate to rest within fr3::kDdqMax (stale stream, operator gone, done)
  };
  Kind kind = Kind::kTwist;
  Twist twist;
  Vector7d dq = Vector7d::Zero();
  std::string reason;   // kStop: why, one line (goes to the log)

  static Command of_twist(const Twist& t);
  static Command of_joint_velocity(const Vector7d& dq_rad_s);
  static Command stop(std::string why);
};
const char* to_string(Command::Kind k);   // "twist", "joint_velocity", "stop"

// What the operator sees at a step.
struct Observation {
  int step = 0;
  double t_s = 0;                 // backend clock
  Vector7d q = Vector7d::Zero();  // rad
  Vector7d dq = Vector7d::Zero(); // rad/s, measured
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();                   // m, world
  Eigen::Matrix3d tcp_rotation = Eigen::Matrix3d::Identity();      // world <- TCP
};

// What went to the robot at a step, and why.
// In monitor mode it is the status the filter would have had; the command sent was u_cmd.
enum class StepStatus : std::uint8_t {
  kUnfiltered,      // no filter ran
  kCertified, kRelaxed, kSafeStop,   // the filter's status (filter/safety_filter.h)
  kTrackingFault,   // the tracking monitor tripped: decelerating, latched
};
const char* to_string(StepStatus s);   // "unfiltered", "certified", "relaxed", "safe_stop", "tracking_fault"

// Valid during StepObserver::on_step and Operator::outcome: the loop reuses it and what its
// pointers show from step to step.
struct StepRecord {
  Observation obs;
  Command::Kind command_kind = Command::Kind::kTwist;
  bool operator_stop = false;     // the operator asked to stop (reason in stop_reason)
  std::string stop_reason;
  Vector7d u_cmd = Vector7d::Zero();    // uncertified joint velocity (IK output, operator's dq, stop ramp)
  Vector7d u_sent = Vector7d::Zero();   // what the backend received
  bool enforced = false;          // a filter acted on u_cmd (not monitor mode, not unfiltered)
  StepStatus status = StepStatus::kUnfiltered;
  // The filter's result this step (acting, or the monitored filter in monitor mode); null if none ran.
  const filter::FilterResult* filter_result = nullptr;
  // The reported filter's exact group h at q (SafetyFilter::evaluate); null without one.
  const std::vector<double>* reported_h = nullptr;
  const filter::TrackingMonitor* tracking = nullptr;   // null when not monitoring
  double operator_us = 0;         // the operator's command(), wall clock (a stream waits for its client)
  double compute_us = 0;          // the loop's own work: IK + filter + monitor, wall clock
  double tick_interval_s = 0;     // backend clock since the previous step (0 at step 0)
  bool late = false;              // compute_us above the control period
  bool missed_deadline = false;   // tick_interval_s above 1.5 control periods
};

// A command source. command() is called once per step; outcome() after the step with what was sent.
class Operator {
 public:
  virtual ~Operator() = default;
  virtual Command command(const Observation& obs, double dt_s) = 0;
  virtual void outcome(const StepRecord& /*record*/) {}
  // Progress of a scripted task, for summaries (0 when the operator has none).
  virtual std::size_t waypoints_total() const { return 0; }
  virtual std::size_t waypoints_reached() const { return 0; }
  virtual bool finished() const { return false; }
};

// Sees every step, in the order attached, after the command was chosen and before it is sent.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const StepRecord& record) = 0;
};

struct LoopSettings {
  filter::DiffIkSettings ik;
  // false (monitor mode): the acting filter certifies every command and its result is reported,
  // but the uncertified command is sent (the paper's "what would the filter have done").
  bool enforce = true;
  bool tracking_monitor = true;   // only when a filter acts
  filter::TrackingMonitorSettings tracking;
};

// The loop's parts; it owns none of them, and all must outlive it.
struct LoopParts {
  robot::RobotBackend* backend = nullptr;       // required
  filter::SafetyFilter* filter = nullptr;       // the acting filter; null: unfiltered
  const filter::SafetyFilter* reported = nullptr;  // barriers evaluated at every q; may be `filter`; null: none
};

struct LoopTiming {
  double control_period_s = 0;
  int steps = 0;
  int late_steps = 0;             // the loop's compute above the control period
  int missed_deadlines = 0;       // backend tick interval above 1.5 periods
  double compute_us_p50 = 0, compute_us_p99 = 0, compute_us_max = 0;
  double tick_interval_max_s = 0;
};

class ControlLoop {
 public:
  // Throws std::invalid_argument without a backend.
  ControlLoop(const LoopParts& parts, const LoopSettings& settings);

  void add_observer(StepObserver& observer);   // must outlive the loop

  // One control step with a command from `op` (told the outcome), or with `command` directly.
  const StepRecord& step(Operator& op);
  const StepRecord& step(const Command& command);
  // `steps` steps of `op`.
  void run(Operator& op, int steps);

  // The observation of the current state, before the next step (what an operator would get).
  Observation observe();
  double control_period_s() const { return dt_s_; }
  int steps_done() const { return step_; }
  const filter::TrackingMonitor* tracking_monitor() const { return tracking_ ? &*tracking_ : nullptr; }
  LoopTiming timing() const;

 private:
  const StepRecord& step_with(Operator* op, const Command* command);
  Vector7d uncertified(const Command& command, const Observation& obs);

  LoopParts parts_;
  LoopSettings settings_;
  double dt_s_;
  filter::DiffIk ik_;
  filter::Fr3Kinematics kin_;
  std::vector<StepObserver*> observers_;
  std::optional<filter::TrackingMonitor> tracking_;
  filter::FilterResult result_;
  std::vector<double> reported_h_, acting_h_;
  StepRecord record_;
  Vector7d u_prev_sent_ = Vector7d::Zero();
  int step_ = 0;
  double prev_t_s_ = 0;
  std::vector<double> compute_us_;
  int late_ = 0, missed_ = 0;
  double max_interval_s_ = 0;
};

}  // namespace semsafe::loop
