// Seeded random and adversarial operator commands for the filter rollouts: phases of 1 to 8 s
// (at 45 Hz) that drive the TCP straight at the laptop's unsafe column, at the books, into the table, in random
// directions (with rotation), or push single joints towards their limits.
#pragma once

#include <random>

#include "filter/diff_ik.h"

namespace semsafe::filter::testing {

enum class Phase { kRandomTwist, kAtLaptopColumn, kAtBooks, kIntoTable, kAtKeyboard, kJointLimit };

class CommandScript {
 public:
  explicit CommandScript(std::uint64_t seed) : rng_(seed) {}

  // The uncertified joint velocity command for this step at configuration q.
  Vector7d next(const Vector7d& q, DiffIk& ik) {
    if (step_++ >= phase_end_) new_phase();
    if (phase_ == Phase::kJointLimit) return joint_push_;
    Fr3Kinematics kin;
    kin.update(q);
    const Eigen::Vector3d x = kin.origin(kFrameTcp);
    Vector6d twist = Vector6d::Zero();
    twist.tail<3>() = omega_;
    switch (phase_) {
      case Phase::kRandomTwist: twist.head<3>() = v_; break;
      case Phase::kAtLaptopColumn: twist.head<3>() = toward(x, Eigen::Vector3d(0.5, -0.2, 0.45)); break;
      case Phase::kAtBooks: twist.head<3>() = toward(x, Eigen::Vector3d(0.5, 0.25, 0.05)); break;
      case Phase::kIntoTable: twist.head<3>() = Eigen::Vector3d(0, 0, -speed_); break;
      case Phase::kAtKeyboard: twist.head<3>() = toward(x, Eigen::Vector3d(0.5, -0.2, 0.01)); break;
      case Phase::kJointLimit: break;
    }
    return ik.solve(q, twist);
  }

  Phase phase() const { return phase_; }

 private:
  Eigen::Vector3d toward(const Eigen::Vector3d& x, const Eigen::Vector3d& target) const {
    const Eigen::Vector3d d = target - x;
    return d.norm() > 1e-6 ? Eigen::Vector3d(speed_ * d.normalized()) : Eigen::Vector3d::Zero();
  }

  void new_phase() {
    phase_end_ = step_ + std::uniform_int_distribution<int>(45, 360)(rng_);
    phase_ = static_cast<Phase>(std::uniform_int_distribution<int>(0, 5)(rng_));
    std::normal_distribution<double> n(0.0, 1.0);
    speed_ = std::uniform_real_distribution<double>(0.1, 0.4)(rng_);             // m/s
    v_ = speed_ * Eigen::Vector3d(n(rng_), n(rng_), n(rng_)).normalized();
    const double w = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);     // rad/s
    omega_ = w * Eigen::Vector3d(n(rng_), n(rng_), n(rng_)).normalized();
    joint_push_.setZero();
    const int j = std::uniform_int_distribution<int>(0, 6)(rng_);
    joint_push_[j] = (std::bernoulli_distribution(0.5)(rng_) ? 1.0 : -1.0) * std::uniform_real_distribution<double>(0.5, 2.0)(rng_);
  }

  std::mt19937_64 rng_;
  int step_ = 0;
  int phase_end_ = 0;
  Phase phase_ = Phase::kRandomTwist;
  double speed_ = 0.2;
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero(), omega_ = Eigen::Vector3d::Zero();
  Vector7d joint_push_ = Vector7d::Zero();
};

}  // namespace semsafe::filter::testing
