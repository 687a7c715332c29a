// Settings of the real-time layer between the safety filter (45 Hz to 1 kHz) and the FR3's 1 kHz
// joint-velocity interface; read from the "realtime" object of the robot configuration.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace semsafe::robot::realtime {

enum class Interpolation {
  kRamp,  // linear ramp from the previous certified command to the new one over one filter period
  kHold,  // the new command is the shaper's target at once (least latency, roughest)
};

struct RealtimeConfig {
  double filter_rate_hz = 45.0;   // how often certified commands arrive (the backend's control_rate_hz)
  double watchdog_s = 0.05;       // a certified command older than this stops the arm
  double limit_margin = 0.9;      // fraction of each FR3 velocity / acceleration / jerk limit used
  double velocity_scale = 1.0;    // (0, 1]: scales certified commands toward zero (first tests)
  Interpolation interpolation = Interpolation::kRamp;
  bool in_simulation = false;     // mujoco backend: run this layer over 1 kHz physics (franka always does)
};

// Reads {"enabled", "watchdog_s", "limit_margin", "velocity_scale", "interpolation"} (each optional)
// over the defaults; filter_rate_hz is left for the caller (it is the backend's control_rate_hz).
// Throws robot::ConfigError("<where>: '<key>' ...") for a bad or unknown key.
RealtimeConfig parse_realtime_config(const nlohmann::json& j, const std::string& where);

// Throws robot::ConfigError("<where>: <field> ...") naming the first bad field, including a watchdog
// shorter than one filter period.
void validate_realtime_config(const RealtimeConfig& config, const std::string& where);

// "ramp" / "hold"; throws ConfigError for anything else.
Interpolation parse_interpolation(const std::string& name, const std::string& where);
const char* interpolation_name(Interpolation mode);

}  // namespace semsafe::robot::realtime
