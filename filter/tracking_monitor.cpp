#include "filter/tracking_monitor.h"

#include "filter/stop_ramp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semsafe::filter {

const char* to_string(TrackingFault f) {
  switch (f) {
    case TrackingFault::kNone: return "none";
    case TrackingFault::kVelocityDeparture: return "velocity_departure";
    case TrackingFault::kBarrierBelowEpsilon: return "barrier_below_epsilon";
  }
  return "none";
}

TrackingMonitor::TrackingMonitor(const TrackingMonitorSettings& settings) : settings_(settings) {
  h_prev_.reserve(64);
  reset();
}

void TrackingMonitor::reset() {
  has_prev_ = prev_certified_ = false;
  step_ = over_bound_ = 0;
  fault_ = TrackingFault::kNone;
  fault_step_ = fault_joint_ = fault_group_ = -1;
  fault_value_ = 0.0;
  last_error_ = std::numeric_limits<double>::quiet_NaN();
  u_prev_.setZero();
  h_prev_.clear();
}

bool TrackingMonitor::observe(const Vector7d& q, const std::vector<double>& group_h, double dt_s) {
  last_error_ = std::numeric_limits<double>::quiet_NaN();
  if (!tripped() && has_prev_ && prev_certified_ && dt_s > 0) {
    const Vector7d error = (q - q_prev_) / dt_s - u_prev_;
    int joint = 0;
    last_error_ = error.cwiseAbs().maxCoeff(&joint);
    over_bound_ = last_error_ > settings_.velocity_error_bound_rad_s ? over_bound_ + 1 : 0;
    if (over_bound_ >= settings_.persistence_steps) {
      fault_ = TrackingFault::kVelocityDeparture;
      fault_joint_ = joint;
      fault_value_ = last_error_;
    }
    for (std::size_t g = 0; !tripped() && g < group_h.size() && g < h_prev_.size(); ++g) {
      const double h = std::isnan(group_h[g]) ? -std::numeric_limits<double>::infinity() : group_h[g];
      if (h < -settings_.barrier_epsilon && h < h_prev_[g] - settings_.descent_tolerance) {
        fault_ = TrackingFault::kBarrierBelowEpsilon;
        fault_group_ = static_cast<int>(g);
        fault_value_ = h;
      }
    }
    if (tripped()) fault_step_ = step_;
  } else if (!prev_certified_) {
    over_bound_ = 0;   // persistence counts consecutive certified ticks only
  }
  q_prev_ = q;
  h_prev_.assign(group_h.begin(), group_h.end());
  for (double& h : h_prev_)
    if (std::isnan(h)) h = -std::numeric_limits<double>::infinity();
  has_prev_ = true;
  ++step_;
  return tripped();
}

void TrackingMonitor::sent(const Vector7d& u, bool certified) {
  u_prev_ = u;
  prev_certified_ = certified;
}

TrackingMonitor::Vector7d TrackingMonitor::stop_command(double dt_s) const {
  return decelerated(u_prev_, dt_s, settings_.ddq_stop_rad_s2);
}

}  // namespace semsafe::filter
