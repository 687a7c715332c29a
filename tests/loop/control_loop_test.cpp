// The control loop as a specification: what reaches the backend for each kind of command, with
// and without a filter; that observers and the operator see every step; that a stop decelerates
// within the FR3's limits; that a backend that does not follow trips the tracking monitor; and
// that the loop's timing counts late steps and missed deadlines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/fr3_spec.h"
#include "filter/safety/filter_test_scene.h"
#include "loop/control_loop.h"

namespace semsafe::loop {
namespace {

using filter::testing::start_q;

// A kinematic arm: q += gain * dq dt per tick (gain 1: perfect tracking; 0: frozen). Refuses a
// non-finite command as the real backends do. The clock can be made to skip ticks.
class KinematicBackend final : public robot::RobotBackend {
 public:
  explicit KinematicBackend(const Vector7d& q0, double dt = 1.0 / 45) : q_(q0), dt_(dt) {}
  robot::JointState read_state() const override {
    robot::JointState s;
    for (int j = 0; j < 7; ++j) {
      s.q[j] = q_[j];
      s.dq[j] = dq_[j] * tracking_gain;
    }
    s.time_s = t_;
    return s;
  }
  void send_velocity(const robot::Joints& dq) override {
    for (double v : dq)
      if (!std::isfinite(v)) throw std::invalid_argument("non-finite command");
    dq_ = Eigen::Map<const Vector7d>(dq.data());
    sent.push_back(dq_);
  }
  void wait_for_tick() override {
    q_ += tracking_gain * dq_ * dt_;
    t_ += dt_ * (1 + skip_ticks);
    skip_ticks = 0;
  }
  double control_period_s() const override { return dt_; }
  std::string name() const override { return "kinematic"; }

  double tracking_gain = 1.0;
  int skip_ticks = 0;   // the next tick's clock moves on by this many extra periods
  std::vector<Vector7d> sent;

 private:
  Vector7d q_, dq_ = Vector7d::Zero();
  double dt_, t_ = 0;
};

class ConstantOperator final : public Operator {
 public:
  explicit ConstantOperator(Command c) : command_(std::move(c)) {}
  Command command(const Observation& obs, double /*dt*/) override {
    seen_steps.push_back(obs.step);
    return command_;
  }
  void outcome(const StepRecord& r) override { outcomes.push_back(r.u_sent); }
  Command command_;
  std::vector<int> seen_steps;
  std::vector<Vector7d> outcomes;
};

// Keeps a copy of every record, and of what its pointers showed at the time (the loop reuses them).
struct Recorder final : StepObserver {
  void on_step(const StepRecord& r) override {
    records.push_back(r);
    certified.push_back(r.filter_result ? r.filter_result->u_cert : Vector7d::Constant(std::nan("")));
    min_h.push_back(r.reported_h ? *std::min_element(r.reported_h->begin(), r.reported_h->end()) : std::nan(""));
  }
  std::vector<StepRecord> records;
  std::vector<Vector7d> certified;
  std::vector<double> min_h;
};

Twist towards(double vx, double vy, double vz) {
  Twist t;
  t.linear = Eigen::Vector3d(vx, vy, vz);
  return t;
}

TEST(ControlLoop, RefusesToRunWithoutABackend) {
  EXPECT_THROW(ControlLoop(LoopParts{}, LoopSettings{}), std::invalid_argument);
}

TEST(ControlLoop, UnfilteredSendsTheDiffIkCommandAndEveryoneSeesEveryStep) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, nullptr, nullptr}, {});
  Recorder rec;
  loop.add_observer(rec);
  ConstantOperator op(Command::of_twist(towards(0.1, 0, 0)));
  loop.run(op, 20);
  ASSERT_EQ(rec.records.size(), 20u);
  EXPECT_EQ(op.seen_steps, std::vector<int>({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19}));
  ASSERT_EQ(op.outcomes.size(), 20u);
  for (std::size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(rec.records[k].status, StepStatus::kUnfiltered);
    EXPECT_EQ(rec.records[k].u_sent, rec.records[k].u_cmd);
    EXPECT_EQ(arm.sent[k], rec.records[k].u_sent);
    EXPECT_EQ(op.outcomes[k], rec.records[k].u_sent);
    EXPECT_EQ(rec.records[k].filter_result, nullptr);
  }
  // The twist moved the TCP along +x.
  EXPECT_GT(rec.records.back().obs.tcp.x() - rec.records.front().obs.tcp.x(), 0.03);
  EXPECT_EQ(loop.steps_done(), 20);
}

TEST(ControlLoop, AJointVelocityCommandSkipsDiffIk) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, nullptr, nullptr}, {});
  Vector7d dq = Vector7d::Zero();
  dq[3] = 0.2;
  const StepRecord& r = loop.step(Command::of_joint_velocity(dq));
  EXPECT_EQ(r.command_kind, Command::Kind::kJointVelocity);
  EXPECT_EQ(r.u_cmd, dq);
  EXPECT_EQ(arm.sent.back(), dq);
}

TEST(ControlLoop, AStopDeceleratesWithinTheFr3LimitsToRest) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, nullptr, nullptr}, {});
  Vector7d dq;
  dq << 0.8, -0.6, 0.5, -0.4, 1.0, -0.9, 0.7;
  loop.step(Command::of_joint_velocity(dq));
  Vector7d prev = dq;
  int steps_to_rest = 0;
  for (int k = 0; k < 20; ++k) {
    const StepRecord& r = loop.step(Command::stop("test: operator gone"));
    EXPECT_TRUE(r.operator_stop);
    EXPECT_EQ(r.stop_reason, "test: operator gone");
    for (int j = 0; j < 7; ++j) {
      EXPECT_LE(std::abs(r.u_sent[j] - prev[j]), fr3::kDdqMax[j] * loop.control_period_s() + 1e-12);
      EXPECT_LE(std::abs(r.u_sent[j]), std::abs(prev[j]));   // never speeds up, never reverses
      EXPECT_GE(r.u_sent[j] * dq[j], 0.0);
    }
    prev = r.u_sent;
    if (steps_to_rest == 0 && r.u_sent.isZero()) steps_to_rest = k + 1;
  }
  // 1.0 rad/s at 10 rad/s^2 is 0.1 s: 5 ticks at 45 Hz.
  EXPECT_EQ(steps_to_rest, 5);
  EXPECT_TRUE(prev.isZero());
}

TEST(ControlLoop, ANonFiniteJointVelocityNeverReachesTheBackend) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, nullptr, nullptr}, {});
  Vector7d bad = Vector7d::Constant(0.1);
  bad[2] = std::nan("");
  const StepRecord& r = loop.step(Command::of_joint_velocity(bad));
  EXPECT_TRUE(r.operator_stop);
  EXPECT_NE(r.stop_reason.find("non-finite"), std::string::npos);
  EXPECT_TRUE(arm.sent.back().allFinite());
  EXPECT_TRUE(arm.sent.back().isZero());
}

class FilteredLoop : public ::testing::Test {
 protected:
  FilteredLoop() : filter_(settings(), filter::testing::laptop_books_scene(settings())) {}
  static filter::FilterSettings settings() {
    filter::FilterSettings s;
    s.dt_s = 1.0 / 45;
    return s;
  }
  filter::SafetyFilter filter_;
};

TEST_F(FilteredLoop, EveryCommandSentIsTheFiltersCertifiedOne) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, &filter_, &filter_}, {});
  Recorder rec;
  loop.add_observer(rec);
  // Straight down towards the table and the books: the filter must intervene.
  ConstantOperator op(Command::of_twist(towards(0.15, 0.1, -0.3)));
  loop.run(op, 90);
  bool modified = false;
  for (std::size_t k = 0; k < rec.records.size(); ++k) {
    const StepRecord& r = rec.records[k];
    ASSERT_NE(r.filter_result, nullptr);
    ASSERT_NE(r.reported_h, nullptr);
    EXPECT_TRUE(r.enforced);
    EXPECT_EQ(r.u_sent, rec.certified[k]);
    EXPECT_NE(r.status, StepStatus::kTrackingFault);   // the kinematic arm tracks perfectly
    modified |= (r.u_sent - r.u_cmd).norm() > 1e-3;
    EXPECT_GE(rec.min_h[k], -0.01);
  }
  EXPECT_TRUE(modified);
}

TEST_F(FilteredLoop, MonitorModeCertifiesButSendsTheUncertifiedCommand) {
  KinematicBackend arm(start_q());
  LoopSettings s;
  s.enforce = false;
  ControlLoop loop({&arm, &filter_, &filter_}, s);
  Recorder rec;
  loop.add_observer(rec);
  ConstantOperator op(Command::of_twist(towards(0.15, 0.1, -0.3)));
  loop.run(op, 60);
  EXPECT_EQ(loop.tracking_monitor(), nullptr);
  for (const StepRecord& r : rec.records) {
    ASSERT_NE(r.filter_result, nullptr);
    EXPECT_FALSE(r.enforced);
    EXPECT_EQ(r.u_sent, r.u_cmd);
  }
}

TEST_F(FilteredLoop, AnArmThatDoesNotFollowTripsTheTrackingMonitorAndStops) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, &filter_, &filter_}, {});
  Recorder rec;
  loop.add_observer(rec);
  ConstantOperator op(Command::of_twist(towards(0.2, 0, 0)));
  loop.run(op, 10);
  arm.tracking_gain = 0.0;   // the servos stop following what was certified
  loop.run(op, 30);
  ASSERT_NE(loop.tracking_monitor(), nullptr);
  EXPECT_TRUE(loop.tracking_monitor()->tripped());
  int first_fault = -1;
  for (const StepRecord& r : rec.records)
    if (r.status == StepStatus::kTrackingFault) {
      first_fault = r.obs.step;
      break;
    }
  ASSERT_GE(first_fault, 10);
  EXPECT_LE(first_fault, 13);   // two consecutive ticks above the bound, judged one step late
  for (const StepRecord& r : rec.records) {
    if (r.obs.step < first_fault) continue;
    EXPECT_EQ(r.status, StepStatus::kTrackingFault);   // latched
  }
  EXPECT_TRUE(rec.records.back().u_sent.isZero());
}

TEST(ControlLoop, TimingCountsMissedDeadlinesOfTheBackendClock) {
  KinematicBackend arm(start_q());
  ControlLoop loop({&arm, nullptr, nullptr}, {});
  ConstantOperator op(Command::of_twist(Twist{}));
  loop.run(op, 5);
  arm.skip_ticks = 2;   // the arm's clock moves on by three periods
  loop.run(op, 5);
  const LoopTiming t = loop.timing();
  EXPECT_EQ(t.steps, 10);
  EXPECT_EQ(t.missed_deadlines, 1);
  EXPECT_NEAR(t.tick_interval_max_s, 3.0 / 45, 1e-9);
  EXPECT_DOUBLE_EQ(t.control_period_s, 1.0 / 45);
  EXPECT_LE(t.compute_us_p50, t.compute_us_max);
}

}  // namespace
}  // namespace semsafe::loop
