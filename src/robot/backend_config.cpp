#include "robot/backend_config.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "robot/mujoco_backend.h"

namespace semsafe::robot {
namespace {

double positive_number(const nlohmann::json& j, const char* key, double fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number() || !std::isfinite(j[key].get<double>()) || j[key].get<double>() <= 0)
    throw ConfigError(where + ": '" + key + "' must be a positive number");
  return j[key].get<double>();
}

std::string string_field(const nlohmann::json& j, const char* key, const std::string& fallback,
                         const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string()) throw ConfigError(where + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

}  // namespace

BackendConfig parse_backend_config(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw ConfigError(where + ": must be a JSON object");
  BackendConfig c;
  c.backend = string_field(j, "backend", c.backend, where);
  c.control_rate_hz = positive_number(j, "control_rate_hz", c.control_rate_hz, where);
  c.physics_rate_hz = positive_number(j, "physics_rate_hz", c.physics_rate_hz, where);
  c.max_tracking_error_rad = positive_number(j, "max_tracking_error_rad", c.max_tracking_error_rad, where);
  c.initial_pose = string_field(j, "initial_pose", c.initial_pose, where);
  c.robot_ip = string_field(j, "robot_ip", c.robot_ip, where);
  if (j.contains("gravity_compensation")) {
    if (!j["gravity_compensation"].is_boolean()) throw ConfigError(where + ": 'gravity_compensation' must be true or false");
    c.gravity_compensation = j["gravity_compensation"].get<bool>();
  }
  if (c.control_rate_hz > c.physics_rate_hz) throw ConfigError(where + ": control_rate_hz exceeds physics_rate_hz");
  if (c.backend == "franka" && c.robot_ip.empty()) throw ConfigError(where + ": backend 'franka' needs 'robot_ip'");
  if (c.backend != "mujoco" && c.backend != "franka")
    throw ConfigError(where + ": unknown backend '" + c.backend + "' (mujoco, franka)");
  return c;
}

std::unique_ptr<RobotBackend> make_backend(const BackendConfig& config, const sim::SimModel* sim) {
  if (config.backend == "mujoco") {
    if (!sim) throw ConfigError("robot: the mujoco backend needs a scene model");
    return std::make_unique<MujocoBackend>(*sim, config);
  }
  if (config.backend == "franka")
    throw ConfigError("robot: backend 'franka' is not part of this build (libfranka was not found at configure time)");
  throw ConfigError("robot: unknown backend '" + config.backend + "' (mujoco, franka)");
}

}  // namespace semsafe::robot
