// The semantic CBF-QP safety filter, problem (3) of the paper: certify(q, u_cmd) returns the joint
// velocity closest to u_cmd (plus the soft rotation cost) that satisfies every semantic,
// environment-collision, self-collision and joint-limit CBF condition. If the QP is infeasible,
// semantic rows and then environment rows are relaxed with penalised slacks (never joint limits or
// self-collision); if it is still infeasible, or the input is not finite, the filter commands a
// safe stop that decelerates its previous output within fr3::kDdqMax. Never returns NaN.
// Sampling: the CBF condition holds in continuous time; at 45 Hz its linearisation misses the
// second-order motion of the barriers, so a certified solution is checked at the predicted next
// state and re-solved with tightened rows (FilterSettings::sampling_corrections).
// Executability: the velocity box is intersected with u_prev +- kDdqMax dt
// (FilterSettings::acceleration_scale) so that a certified command is one the arm can follow;
// without it the 12 N m wrist servos saturate after command jumps and the motion departs from the
// certificate (issue 19; the loop's TrackingMonitor catches what remains).
// After construction a step allocates nothing (proved with EIGEN_RUNTIME_NO_MALLOC and a counting
// operator new in tests/filter/safety/).
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "filter/barriers/barrier.h"
#include "filter/filter_scene.h"
#include "filter/filter_settings.h"
#include "filter/qp_builder.h"

namespace semsafe::filter {

enum class FilterStatus : std::uint8_t {
  kCertified,   // the QP with every constraint hard was solved
  kRelaxed,     // solved only after relaxing semantic (and maybe environment) rows
  kSafeStop,    // no certified input: decelerating the previous command
};
const char* to_string(FilterStatus s);

struct RowReport {
  const std::string* name;   // h_<kind>_<...>, owned by the filter
  BarrierKind kind;
  double h;
  bool active;               // binding at the solution
};

struct FilterResult {
  Vector7d u_cert = Vector7d::Zero();
  FilterStatus status = FilterStatus::kSafeStop;
  const char* reason = "";         // static one-line explanation when not kCertified
  std::vector<RowReport> rows;     // the rows of this step's QP (after pruning)
  std::vector<double> group_h;     // smallest h per group (see SafetyFilter::group_names); +inf: far
  int num_candidates = 0;          // rows offered by the barriers before the redundancy test
  int num_active = 0;
  double slack_sem = 0.0, slack_env = 0.0;   // slack used per priority (0 unless relaxed)
  int qp_iterations = 0;
  int sampling_corrections = 0;    // re-solves with tightened rows (FilterSettings::sampling_corrections)
  double solve_us = 0.0;           // QP solves of this step
  double step_us = 0.0;            // the whole certify() call
};

// Smallest h per barrier kind over a filter's groups, told apart by their names' prefixes (h_sem_,
// h_env_, h_self_, h_lim_): +inf for a kind without a group, -inf where an h is NaN (a barrier that
// cannot be evaluated counts as violated, never as far away).
struct KindMinima {
  double sem, env, self, lim;
};
KindMinima kind_minima(const std::vector<std::string>& group_names, const std::vector<double>& group_h);

class SafetyFilter {
 public:
  // Throws SettingsError / std::invalid_argument naming what is wrong.
  SafetyFilter(const FilterSettings& settings, const FilterScene& scene);
  ~SafetyFilter();

  // Allocation-free when out has been returned by make_result() (or a previous certify).
  void certify(const Vector7d& q, const Vector7d& u_cmd, FilterResult& out);
  FilterResult certify(const Vector7d& q, const Vector7d& u_cmd);
  FilterResult make_result() const;   // sized for this filter

  // Desired TCP rotation of the rotation cost (the orientation at grasp). Until it is set, the
  // first certified state's TCP rotation is captured (never a default that would spin the wrist).
  void set_desired_rotation(const Eigen::Matrix3d& R_des) {
    R_des_ = R_des;
    has_R_des_ = true;
  }
  void capture_desired_rotation(const Vector7d& q);
  void set_rotation_weights(const Eigen::Vector2d& w_rot) { w_rot_ = w_rot; }
  const Eigen::Vector2d& rotation_weights() const { return w_rot_; }

  // Forget the previous command (safe stop reference) and the QP warm start.
  void reset();

  const std::vector<std::string>& group_names() const { return group_names_; }
  // Exact smallest h of every group at q, without pruning (monitoring, tests).
  void evaluate(const Vector7d& q, std::vector<double>& group_h) const;

  int relaxed_steps() const { return relaxed_steps_; }
  int safe_stops() const { return safe_stops_; }
  int max_rows() const { return max_rows_; }
  const FilterSettings& settings() const { return settings_; }

 private:
  enum class QpOutcome { kAccepted, kInfeasible, kIterationLimit, kInvalid, kRejected };
  QpOutcome run_qp(Relaxation relax, bool with_offset, FilterResult& out);
  void solve_all(const Vector7d& q, FilterResult& out);
  void correct_for_sampling(const Vector7d& q, FilterResult& out);
  void fill_cost(const Vector7d& u_cmd);
  void safe_stop(const char* reason, FilterResult& out);
  void limit_acceleration(VelocityBox& box) const;
  void report_rows(const qp::QpResult* r, FilterResult& out) const;   // r = nullptr: no active set

  FilterSettings settings_;
  Fr3Kinematics kin_, kin_next_;     // current and predicted next state
  RobotSpheres spheres_, spheres_next_;
  std::vector<std::unique_ptr<Barrier>> barriers_;
  std::vector<std::string> group_names_;
  int max_rows_ = 0;
  ConstraintRows rows_;
  Eigen::VectorXd rhs_offset_;       // sampling correction per row
  const qp::QpResult* last_result_ = nullptr;
  QpBuilder builder_;
  qp::DenseQpSolver solver_;
  QpCost cost_;
  VelocityBox box_;
  SlackPenalty penalty_;
  Eigen::Matrix3d R_des_ = Eigen::Matrix3d::Identity();
  bool has_R_des_ = false;
  Eigen::Vector2d w_rot_ = Eigen::Vector2d::Zero();
  Vector7d u_prev_ = Vector7d::Zero();
  int relaxed_steps_ = 0;
  int safe_stops_ = 0;
};

}  // namespace semsafe::filter
