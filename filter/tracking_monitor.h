// The tracking monitor of the control loop (issue 19, item 2): a filter's certificate holds for
// the motion it certified, not for whatever the arm does. Each step the monitor compares what the
// arm did during the last tick with what was certified for it, and trips when
//   (a) the tick-mean joint velocity (q_k - q_{k-1}) / dt departs from the certified command
//       u_{k-1} by more than velocity_error_bound_rad_s (inf-norm) on persistence_steps
//       consecutive certified ticks, or
//   (b) after a certified tick any of the acting filter's barriers is below -barrier_epsilon and
//       lower than one step before (by more than descent_tolerance): the certificate failed.
// Once tripped it latches (it stays tripped for the rest of the episode; a reset() is the
// operator's decision, never automatic) and stop_command() decelerates the last command sent to
// zero, each joint changing by at most ddq_max dt per tick (fr3::kDdqMax, 10 rad/s^2).
// The FR3's jerk limit (fr3::kDddqMax, 5000 rad/s^3) is not binding at a 45 Hz control rate: a
// change of acceleration by ddq_max per tick is 10 / 0.022 = 455 rad/s^3.
//
// The bound (velocity_error_bound_rad_s = 0.25 rad/s for 2 ticks): in free motion under the
// scripted teleoperator the simulated arm tracks the certified command with a tick-mean error of
// at most 0.012 rad/s (p99 0.004; issue-19 measurement, README), 20x below the bound. One tick with
// error e moves the arm by at most |e| dt from the certified prediction, changing a barrier by at
// most |grad h|_1 |e|_inf dt; (b) catches any such single-tick departure that matters, (a) one
// that persists whether it matters yet or not (contact, a servo that does not follow).
// Allocation-free after the first observe() (the group count is then fixed).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "core/fr3_spec.h"

namespace semsafe::filter {

struct TrackingMonitorSettings {
  double velocity_error_bound_rad_s = 0.25;   // |(q_k - q_{k-1})/dt - u_{k-1}|_inf
  int persistence_steps = 2;                  // consecutive certified ticks above the bound
  double barrier_epsilon = 0.01;              // h below -epsilon after a certified tick ...
  double descent_tolerance = 1e-3;            // ... and lower than the step before by this
  fr3::JointArray ddq_stop_rad_s2 = fr3::kDdqMax;
};

enum class TrackingFault : std::uint8_t { kNone, kVelocityDeparture, kBarrierBelowEpsilon };
const char* to_string(TrackingFault f);   // "none", "velocity_departure", "barrier_below_epsilon"

class TrackingMonitor {
 public:
  using Vector7d = Eigen::Matrix<double, 7, 1>;
  explicit TrackingMonitor(const TrackingMonitorSettings& settings = {});

  // Step k: the measured q and the acting filter's group h (SafetyFilter::evaluate) at q. Judges
  // the tick that led here against what was sent at step k-1 (see sent()). Returns tripped().
  bool observe(const Vector7d& q, const std::vector<double>& group_h, double dt_s);
  // What step k sends, and whether it was certified (only certified ticks are judged).
  void sent(const Vector7d& u, bool certified);
  // The next command of the stop: the last command sent, each joint moved towards zero by at most
  // ddq_stop dt. Call once per step after tripping, and pass the result to sent().
  Vector7d stop_command(double dt_s) const;

  bool tripped() const { return fault_ != TrackingFault::kNone; }
  TrackingFault fault() const { return fault_; }
  int fault_step() const { return fault_step_; }          // the step it tripped at (-1: never)
  int fault_joint() const { return fault_joint_; }        // 0-based joint of (a), -1 otherwise
  int fault_group() const { return fault_group_; }        // group index of (b), -1 otherwise
  double fault_value() const { return fault_value_; }     // the error (rad/s) or the h that tripped it
  double last_velocity_error() const { return last_error_; }   // rad/s, NaN when not judged
  void reset();

 private:
  TrackingMonitorSettings settings_;
  Vector7d q_prev_ = Vector7d::Zero(), u_prev_ = Vector7d::Zero();
  std::vector<double> h_prev_;
  bool has_prev_ = false, prev_certified_ = false;
  int step_ = 0, over_bound_ = 0;
  TrackingFault fault_ = TrackingFault::kNone;
  int fault_step_ = -1, fault_joint_ = -1, fault_group_ = -1;
  double fault_value_ = 0.0, last_error_ = 0.0;
};

}  // namespace semsafe::filter
