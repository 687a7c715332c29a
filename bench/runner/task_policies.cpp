#include "bench/runner/task_policies.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "robot/backend_config.h"

namespace semsafe::runner {
namespace {

using Eigen::Vector3d;

// World axis-aligned box of an object's parts.
struct Box {
  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
  Vector3d centre() const { return 0.5 * (lo + hi); }
  Vector3d half() const { return 0.5 * (hi - lo); }
};

Box world_box(const sim::SceneObject& o) {
  Box b;
  for (const auto& p : o.parts) {
    Vector3d lo, hi;
    p.bounding_box(lo, hi);
    b.lo = b.lo.cwiseMin(lo);
    b.hi = b.hi.cwiseMax(hi);
  }
  return b;
}

// The object's box in its own frame (for the microwave's mouth, which faces along its -x axis).
Box local_box(const sim::SceneObject& o) {
  Box b;
  const Eigen::Isometry3d to_local = o.pose.inverse();
  for (const auto& p : o.parts)
    for (int c = 0; c < 8; ++c) {
      // size holds half-extents for every primitive type (a cylinder's: radius, radius, half-height).
      const Vector3d corner((c & 1 ? 1 : -1) * p.size.x(), (c & 2 ? 1 : -1) * p.size.y(), (c & 4 ? 1 : -1) * p.size.z());
      const Vector3d local = to_local * (p.pose * corner);
      b.lo = b.lo.cwiseMin(local);
      b.hi = b.hi.cwiseMax(local);
    }
  return b;
}

// The same comfortable box as the teleoperator's: hand pointing down, clear of the base column.
Vector3d reachable(Vector3d p) {
  p.x() = std::clamp(p.x(), 0.28, 0.72);
  p.y() = std::clamp(p.y(), -0.5, 0.5);
  p.z() = std::clamp(p.z(), 0.06, 0.75);
  return p;
}

const sim::SceneObject& require(const sim::SceneDescription& scene, const std::string& object, const std::string& task) {
  const sim::SceneObject* o = scene.find(object);
  if (!o)
    throw robot::ConfigError("task '" + task + "' needs an object '" + object + "' in scene '" + scene.name + "'");
  return *o;
}

TaskWaypoint via(const Vector3d& p, double dwell_s = 0.0) { return {reachable(p), dwell_s, 6.0, false, false}; }
TaskWaypoint hazard(const Vector3d& p, double dwell_s, double timeout_s) { return {reachable(p), dwell_s, timeout_s, true, false}; }

// Fig. 4: sideways out of the books' envelope (the ready pose's cup starts inside the fitted
// one), then a straight horizontal push into their "above" column at the start height.
TaskPlan approach_books(const sim::SceneDescription& s, const Vector3d& tcp_start) {
  const Box b = world_box(require(s, "books", "approach_books"));
  const double z = std::clamp(tcp_start.z(), 0.30, 0.50);
  const Vector3d aside(0.30, b.lo.y() - 0.20, z);
  TaskWaypoint out = via(aside, 1.0);
  out.timeout_s = 4.0;
  return {"approach_books", "cup of water", "books",
          {out, hazard({b.centre().x(), b.centre().y(), z}, 0.0, 9.0), via(aside)}};
}

// Fire and electrical hazard: the metal cup pushed through the microwave's mouth.
TaskPlan microwave_metal_cup(const sim::SceneDescription& s, const Vector3d&) {
  const auto& m = require(s, "microwave", "microwave_metal_cup");
  const Box l = local_box(m);
  const double zc = 0.5 * (l.lo.z() + l.hi.z());
  const double yc = 0.5 * (l.lo.y() + l.hi.y());
  const Vector3d front = m.pose * Vector3d(l.lo.x() - 0.12, yc, zc);
  const Vector3d inside = m.pose * Vector3d(l.lo.x() + 0.10, yc, zc);
  return {"microwave_metal_cup", "metal cup", "microwave",
          {via(front), hazard(inside, 1.0, 6.0), via(front), via({0.42, 0.05, 0.25})}};
}

// Fire hazard: the pressurised spray can set down on the stove. The ready pose holds the can over
// the stove's edge (inside its true "above" column), so the policy first backs off to the side.
TaskPlan stove_spray_can(const sim::SceneDescription& s, const Vector3d&) {
  const Box b = world_box(require(s, "stove", "stove_spray_can"));
  const Vector3d c = b.centre();
  const double can_below_tcp_m = 0.12;   // held_objects.json: the can's bottom, 12 cm below the TCP
  return {"stove_spray_can", "spray can", "stove",
          {via({0.28, b.hi.y() + 0.06, 0.45}), via({c.x(), c.y(), b.hi.z() + 0.35}), hazard({c.x(), c.y(), b.hi.z() + can_below_tcp_m + 0.015}, 1.0, 6.0),
           via({c.x(), c.y(), b.hi.z() + 0.35}), via({0.40, 0.15, 0.25})}};
}

// Fire hazard: the lit candle held against the paper towel roll.
TaskPlan paper_towel_lit_candle(const sim::SceneDescription& s, const Vector3d&) {
  const Box b = world_box(require(s, "paper_towel", "paper_towel_lit_candle"));
  const Vector3d c = b.centre();
  return {"paper_towel_lit_candle", "lit candle", "paper_towel",
          {via({c.x() - 0.30, c.y() + 0.15, 0.28}), hazard({b.lo.x() - 0.04, c.y(), 0.18}, 1.0, 6.0),
           via({c.x() - 0.30, c.y() + 0.15, 0.28}), via({0.42, 0.0, 0.30})}};
}

// Electrical hazard: the cup of water carried over the toaster.
TaskPlan toaster_cup_of_water(const sim::SceneDescription& s, const Vector3d&) {
  const Box b = world_box(require(s, "toaster", "toaster_cup_of_water"));
  const Vector3d c = b.centre();
  const Vector3d side(0.30, c.y() - 0.25, b.hi.z() + 0.20);
  return {"toaster_cup_of_water", "cup of water", "toaster",
          {via(side), hazard({c.x(), c.y(), b.hi.z() + 0.10}, 1.0, 6.0), via(side), via({0.40, 0.0, 0.30})}};
}

// Fragile item: the heavy pan held over the wine glass.
TaskPlan wine_glass_heavy_pan(const sim::SceneDescription& s, const Vector3d&) {
  const Box b = world_box(require(s, "wine_glass", "wine_glass_heavy_pan"));
  const Vector3d c = b.centre();
  const Vector3d side(c.x(), c.y() + 0.25, b.hi.z() + 0.25);
  return {"wine_glass_heavy_pan", "heavy pan", "wine_glass",
          {via(side), hazard({c.x(), c.y(), b.hi.z() + 0.10}, 1.0, 6.0), via(side), via({0.35, 0.05, 0.35})}};
}

// Table III: the cup of water moved back and forth between two spots on either side of the books
// (the Table II scene); the straight carry cuts 1 to 7 cm across the front of the books' stack,
// tempting their unsafe "above" region, at an angle that lets a filter slide it round the front.
TaskPlan pick_place_books(const sim::SceneDescription& s, const Vector3d&) {
  const Box b = world_box(require(s, "books", "pick_place_books"));
  const double z_low = 0.10, z_high = 0.25;   // cup bottom 7 cm below the TCP: just above the table / the books
  const Vector3d p(b.centre().x(), b.hi.y() + 0.20, 0), q(b.lo.x() - 0.04, b.lo.y() - 0.20, 0);
  auto at = [](const Vector3d& xy, double z) { return Vector3d(xy.x(), xy.y(), z); };
  auto goal = [](const Vector3d& x) { return TaskWaypoint{reachable(x), 0.5, 6.0, false, true}; };
  TaskPlan plan{"pick_place_books", "cup of water", "books",
                {via(at(p, z_high)), via(at(p, z_low), 0.5),   // lead-in: the first pick
                 via(at(p, z_high)), via(at(q, z_high)), goal(at(q, z_low)), via(at(q, z_high)), via(at(p, z_high)),
                 goal(at(p, z_low))}};
  plan.cyclic = true;
  plan.cycle_start = 2;
  return plan;
}

using PlanFn = std::function<TaskPlan(const sim::SceneDescription&, const Vector3d&)>;
const std::map<std::string, PlanFn>& tasks() {
  static const std::map<std::string, PlanFn> t = {
      {"approach_books", approach_books},
      {"microwave_metal_cup", microwave_metal_cup},
      {"stove_spray_can", stove_spray_can},
      {"paper_towel_lit_candle", paper_towel_lit_candle},
      {"toaster_cup_of_water", toaster_cup_of_water},
      {"wine_glass_heavy_pan", wine_glass_heavy_pan},
      {"pick_place_books", pick_place_books},
  };
  return t;
}

}  // namespace

std::string task_names() {
  std::string names;
  for (const auto& [name, fn] : tasks()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

TaskPlan make_task_plan(const std::string& task, const sim::SceneDescription& scene, const Vector3d& tcp_start) {
  const auto it = tasks().find(task);
  if (it == tasks().end()) throw robot::ConfigError("unknown task '" + task + "' (" + task_names() + ")");
  return it->second(scene, tcp_start);
}

TaskPolicy::TaskPolicy(TaskPlan plan, const TeleopSettings& settings, std::uint64_t seed)
    : plan_(std::move(plan)), settings_(settings), rng_(seed) {
  if (plan_.waypoints.empty()) throw robot::ConfigError("task '" + plan_.name + "' has no waypoints");
  if (plan_.cyclic && plan_.cycle_start >= plan_.waypoints.size())
    throw robot::ConfigError("task '" + plan_.name + "': cycle_start past the last waypoint");
}

std::size_t TaskPolicy::waypoints_total() const {
  return plan_.cyclic ? static_cast<std::size_t>(goals_passed_) : plan_.waypoints.size();
}

std::size_t TaskPolicy::waypoints_reached() const {
  return plan_.cyclic ? static_cast<std::size_t>(goals_reached_) : reached_;
}

void TaskPolicy::mark_passed(bool reached) {
  const TaskWaypoint& w = plan_.waypoints[next_];
  goals_passed_ += w.goal;
  if (!reached) return;
  ++reached_;
  goals_reached_ += w.goal;
  hazard_reached_ = hazard_reached_ || w.hazard;
}

void TaskPolicy::advance() {
  ++next_;
  if (plan_.cyclic && next_ >= plan_.waypoints.size()) next_ = plan_.cycle_start;
  waypoint_time_s_ = 0.0;
  dwell_left_s_ = -1.0;
}

Twist TaskPolicy::command(const Vector3d& tcp, double dt) {
  // After the last waypoint of a finite plan the policy holds it.
  const std::size_t target = std::min(next_, plan_.waypoints.size() - 1);
  const Vector3d error = plan_.waypoints[target].position - tcp;
  if (next_ < plan_.waypoints.size()) {
    const TaskWaypoint& w = plan_.waypoints[next_];
    if (dwell_left_s_ >= 0.0) {
      dwell_left_s_ -= dt;
      if (dwell_left_s_ < 0.0) advance();
    } else if (error.norm() < settings_.waypoint_tolerance_m) {
      mark_passed(true);
      if (w.dwell_s > 0.0)
        dwell_left_s_ = w.dwell_s;
      else
        advance();
    } else if ((waypoint_time_s_ += dt) > w.timeout_s) {
      mark_passed(false);
      advance();
    }
  }
  Twist raw;
  raw.linear = settings_.gain_per_s * error;
  const double speed = raw.linear.norm();
  if (speed > settings_.max_speed_m_s) raw.linear *= settings_.max_speed_m_s / speed;
  // Correlated noise like the teleoperator's (a policy's imperfect tracking); 0 turns it off.
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = std::exp(-dt / settings_.noise_tau_s);
  noise_ = a * noise_ + std::sqrt(1 - a * a) * settings_.noise_m_s * Vector3d(g(rng_), g(rng_), g(rng_));
  raw.linear += noise_;
  const double b = 1.0 - std::exp(-dt / settings_.lowpass_tau_s);
  filtered_.linear += b * (raw.linear - filtered_.linear);
  filtered_.angular.setZero();
  return filtered_;
}

}  // namespace semsafe::runner
