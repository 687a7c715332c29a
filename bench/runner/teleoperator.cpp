#include "bench/runner/teleoperator.h"

#include <algorithm>
#include <cmath>

namespace semsafe::runner {
namespace {

void object_box(const sim::SceneObject& o, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(1e9);
  hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& p : o.parts) {
    Eigen::Vector3d a, b;
    p.bounding_box(a, b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
}

Eigen::Vector3d reachable(Eigen::Vector3d p) {
  // A box the FR3's TCP reaches with the hand pointing down, away from the base column.
  p.x() = std::clamp(p.x(), 0.28, 0.72);
  p.y() = std::clamp(p.y(), -0.5, 0.5);
  p.z() = std::clamp(p.z(), 0.06, 0.75);
  return p;
}

}  // namespace

std::vector<Eigen::Vector3d> crossing_waypoints(const sim::SceneDescription& scene, const Eigen::Vector3d& start,
                                                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  std::vector<const sim::SceneObject*> objects;
  for (const auto& o : scene.objects)
    if (!o.is_support) objects.push_back(&o);
  std::shuffle(objects.begin(), objects.end(), rng);

  std::vector<Eigen::Vector3d> w;
  auto add = [&](const Eigen::Vector3d& p) { w.push_back(reachable(p + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)))); };
  for (const auto* o : objects) {
    Eigen::Vector3d lo, hi;
    object_box(*o, lo, hi);
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    // Floating: its largest part (a balloon's body, not its string) is well above the table.
    const auto largest = std::max_element(o->parts.begin(), o->parts.end(), [](const auto& a, const auto& b) {
      return a.volume() < b.volume();
    });
    Eigen::Vector3d body_lo, body_hi;
    largest->bounding_box(body_lo, body_hi);
    const bool floating = body_lo.z() > 0.2;
    if (floating) {
      add({c.x(), c.y(), body_lo.z() - 0.12});          // under it
      add({c.x() - (hi.x() - lo.x()) / 2 - 0.08, c.y(), c.z()});   // beside it
    } else {
      add({c.x(), c.y(), std::max(hi.z() + 0.12, 0.25)});          // through its "above" region
      add({c.x(), c.y(), hi.z() + 0.04});                           // down toward it
      add({c.x() - (hi.x() - lo.x()) / 2 - 0.07, c.y(), std::max(0.5 * (lo.z() + hi.z()), 0.08)});   // beside it
    }
  }
  w.push_back(reachable(start));
  return w;
}

ScriptedTeleoperator::ScriptedTeleoperator(std::vector<Eigen::Vector3d> waypoints, const TeleopSettings& settings,
                                           std::uint64_t seed)
    : waypoints_(std::move(waypoints)), settings_(settings), rng_(seed) {
  std::normal_distribution<double> g(0.0, 1.0);
  rotation_axis_ = Eigen::Vector3d(g(rng_), g(rng_), g(rng_)).normalized();
  rotation_phase_ = std::uniform_real_distribution<double>(0.0, 2 * M_PI)(rng_);
}

Twist ScriptedTeleoperator::command(const Eigen::Vector3d& tcp, double dt) {
  time_s_ += dt;
  Twist raw;
  if (!done()) {
    const Eigen::Vector3d error = waypoints_[next_] - tcp;
    waypoint_time_s_ += dt;
    const bool reached = error.norm() < settings_.waypoint_tolerance_m;
    if (reached || waypoint_time_s_ > settings_.waypoint_timeout_s) {
      reached_ += reached;
      ++next_;
      waypoint_time_s_ = 0.0;
    }
    raw.linear = settings_.gain_per_s * error;
    const double speed = raw.linear.norm();
    if (speed > settings_.max_speed_m_s) raw.linear *= settings_.max_speed_m_s / speed;
  }
  // Ornstein-Uhlenbeck noise: correlated over noise_tau_s like a human hand's wobble.
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = std::exp(-dt / settings_.noise_tau_s);
  noise_ = a * noise_ + std::sqrt(1 - a * a) * settings_.noise_m_s * Eigen::Vector3d(g(rng_), g(rng_), g(rng_));
  raw.linear += noise_;
  // The operator also twists the wrist now and then (what the rotation constraint must resist).
  raw.angular = settings_.rotation_rate_rad_s *
                std::sin(2 * M_PI * time_s_ / settings_.rotation_period_s + rotation_phase_) * rotation_axis_;

  const double b = 1.0 - std::exp(-dt / settings_.lowpass_tau_s);
  filtered_.linear += b * (raw.linear - filtered_.linear);
  filtered_.angular += b * (raw.angular - filtered_.angular);
  return filtered_;
}

AdversarialOperator::AdversarialOperator(const sim::SceneDescription& scene, double max_speed, double max_rotation,
                                         std::uint64_t seed)
    : max_speed_(max_speed), max_rotation_(max_rotation), rng_(seed) {
  for (const auto& o : scene.objects) {
    if (o.is_support) continue;
    Eigen::Vector3d lo, hi;
    object_box(o, lo, hi);
    const Eigen::Vector3d c = 0.5 * (lo + hi);
    targets_.push_back(c);
    targets_.push_back({c.x(), c.y(), hi.z() + 0.1});
    targets_.push_back({c.x(), c.y(), lo.z() - 0.1});
  }
}

void AdversarialOperator::new_segment(const Eigen::Vector3d& tcp) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  remaining_s_ = 0.3 + 1.2 * unit(rng_);
  aiming_ = !targets_.empty() && unit(rng_) < 0.6;
  const double speed = max_speed_ * (0.3 + 0.7 * unit(rng_));
  if (aiming_) {
    target_ = targets_[static_cast<size_t>(unit(rng_) * targets_.size()) % targets_.size()];
    current_.linear = speed * (target_ - tcp).normalized();
  } else {
    current_.linear = speed * Eigen::Vector3d(g(rng_), g(rng_), g(rng_)).normalized();
  }
  current_.angular = max_rotation_ * unit(rng_) * Eigen::Vector3d(g(rng_), g(rng_), g(rng_)).normalized();
}

Twist AdversarialOperator::command(const Eigen::Vector3d& tcp, double dt) {
  remaining_s_ -= dt;
  if (remaining_s_ <= 0) new_segment(tcp);
  if (aiming_) current_.linear = current_.linear.norm() * (target_ - tcp).normalized();
  return current_;
}

}  // namespace semsafe::runner
