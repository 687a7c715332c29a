#include "stream/stream_settings.h"

#include <unistd.h>

#include <cmath>

#include "core/key_check.h"
#include "robot/backend_config.h"

namespace semsafe::stream {
namespace {

double seconds(const nlohmann::json& j, const char* key, double fallback, const std::string& where, bool allow_zero) {
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j[key];
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0 || (!allow_zero && v.get<double>() == 0))
    throw robot::ConfigError(where + ": " + key + ": must be a finite " + (allow_zero ? "non-negative" : "positive") +
                             " number of seconds");
  return v.get<double>();
}

}  // namespace

StreamSettings parse_stream_settings(const nlohmann::json& j, const std::string& where, const StreamSettings& defaults) {
  if (!j.is_object()) throw robot::ConfigError(where + ": must be a JSON object");
  if (const auto unknown = core::unknown_key_in(
          j, {"endpoint", "timeout_s", "first_timeout_s", "idle_wait_s", "max_age_s", "future_tolerance_s"}))
    throw robot::ConfigError(where + ": " + *unknown);
  StreamSettings s = defaults;
  if (j.contains("endpoint")) {
    if (!j["endpoint"].is_string()) throw robot::ConfigError(where + ": endpoint: must be a string");
    s.endpoint = j["endpoint"].get<std::string>();
    if (!s.endpoint.empty() && s.endpoint.rfind("ipc://", 0) != 0 && s.endpoint.rfind("tcp://", 0) != 0)
      throw robot::ConfigError(where + ": endpoint: '" + core::one_line(s.endpoint, 60) +
                               "' is neither ipc://PATH nor tcp://HOST:PORT");
  }
  s.timeout_s = seconds(j, "timeout_s", s.timeout_s, where, false);
  s.first_timeout_s = seconds(j, "first_timeout_s", s.first_timeout_s, where, false);
  s.idle_wait_s = seconds(j, "idle_wait_s", s.idle_wait_s, where, true);
  s.max_age_s = seconds(j, "max_age_s", s.max_age_s, where, true);
  s.future_tolerance_s = seconds(j, "future_tolerance_s", s.future_tolerance_s, where, true);
  return s;
}

nlohmann::json to_json(const StreamSettings& s) {
  return {{"endpoint", s.endpoint},   {"timeout_s", s.timeout_s}, {"first_timeout_s", s.first_timeout_s},
          {"idle_wait_s", s.idle_wait_s}, {"max_age_s", s.max_age_s}, {"future_tolerance_s", s.future_tolerance_s}};
}

std::string resolved_endpoint(const StreamSettings& s) {
  if (!s.endpoint.empty()) return s.endpoint;
  return "ipc:///tmp/semsafe-" + std::to_string(::getpid()) + ".sock";
}

}  // namespace semsafe::stream
