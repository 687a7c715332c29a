#include "robot/realtime/realtime_config.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/key_check.h"
#include "robot/backend_config.h"

namespace semsafe::robot::realtime {

void validate_realtime_config(const RealtimeConfig& c, const std::string& where) {
  // The layer runs at 1 kHz, so a filter faster than that would never be seen in full.
  if (!(std::isfinite(c.filter_rate_hz) && c.filter_rate_hz > 0 && c.filter_rate_hz <= 1000.0))
    throw ConfigError(where + ": filter rate (control_rate_hz) must be in (0, 1000] Hz");
  if (!(std::isfinite(c.watchdog_s) && c.watchdog_s > 0))
    throw ConfigError(where + ": 'watchdog_s' must be a positive number of seconds");
  if (c.watchdog_s * c.filter_rate_hz < 1.0)
    throw ConfigError(where + ": 'watchdog_s' is shorter than one filter period (1 / control_rate_hz)");
  if (!(c.limit_margin > 0 && c.limit_margin <= 1.0))
    throw ConfigError(where + ": 'limit_margin' must be in (0, 1]");
  if (!(c.velocity_scale > 0 && c.velocity_scale <= 1.0))
    throw ConfigError(where + ": 'velocity_scale' must be in (0, 1]");
}

Interpolation parse_interpolation(const std::string& name, const std::string& where) {
  if (name == "ramp") return Interpolation::kRamp;
  if (name == "hold") return Interpolation::kHold;
  throw ConfigError(where + ": 'interpolation' must be \"ramp\" or \"hold\", got \"" + core::one_line(name, 40) + "\"");
}

namespace {

double number_in(const nlohmann::json& j, const char* key, double fallback, double lo, double hi, bool lo_open,
                 const std::string& where, const char* range) {
  if (!j.contains(key)) return fallback;
  const auto& v = j[key];
  const bool ok = v.is_number() && std::isfinite(v.get<double>()) && (lo_open ? v.get<double>() > lo : v.get<double>() >= lo) &&
                  v.get<double>() <= hi;
  if (!ok) throw ConfigError(where + ": '" + key + "' must be a number in " + range);
  return v.get<double>();
}

}  // namespace

RealtimeConfig parse_realtime_config(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw ConfigError(where + ": must be a JSON object");
  if (const auto unknown = core::unknown_key_in(j, {"enabled", "watchdog_s", "limit_margin", "velocity_scale", "interpolation"}))
    throw ConfigError(where + ": " + *unknown);
  RealtimeConfig c;
  if (j.contains("enabled")) {
    if (!j["enabled"].is_boolean()) throw ConfigError(where + ": 'enabled' must be true or false");
    c.in_simulation = j["enabled"].get<bool>();
  }
  c.watchdog_s = number_in(j, "watchdog_s", c.watchdog_s, 0.0, 1.0, true, where, "(0, 1] seconds");
  c.limit_margin = number_in(j, "limit_margin", c.limit_margin, 0.0, 1.0, true, where, "(0, 1]");
  c.velocity_scale = number_in(j, "velocity_scale", c.velocity_scale, 0.0, 1.0, true, where, "(0, 1]");
  if (j.contains("interpolation")) {
    if (!j["interpolation"].is_string()) throw ConfigError(where + ": 'interpolation' must be \"ramp\" or \"hold\"");
    c.interpolation = parse_interpolation(j["interpolation"].get<std::string>(), where);
  }
  return c;
}

const char* interpolation_name(Interpolation mode) { return mode == Interpolation::kRamp ? "ramp" : "hold"; }

}  // namespace semsafe::robot::realtime
