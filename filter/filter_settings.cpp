#include "filter/filter_settings.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "core/key_check.h"

namespace semsafe::filter {
namespace {

using nlohmann::json;

json class_k_json(const ClassK& k) { return {{"shape", std::string(to_string(k.shape))}, {"gamma", k.gamma}, {"weight", k.weight}}; }

double number(const json& j, const std::string& key) {
  if (!j.at(key).is_number()) throw SettingsError("filter settings: " + key + " must be a number");
  return j.at(key).get<double>();
}

ClassK class_k_from(const json& j, const std::string& key, ClassK k) {
  const json& v = j.at(key);
  if (!v.is_object()) throw SettingsError("filter settings: " + key + " must be an object {shape, gamma, weight}");
  for (const auto& [field, value] : v.items()) {
    if (field == "shape") {
      const auto shape = value.is_string() ? parse_class_k_shape(value.get<std::string>()) : std::nullopt;
      if (!shape) throw SettingsError("filter settings: " + key + ".shape must be \"quadratic\" or \"linear\"");
      k.shape = *shape;
    } else if (field == "gamma") {
      k.gamma = number(v, "gamma");
    } else if (field == "weight") {
      k.weight = number(v, "weight");
    } else {
      throw SettingsError("filter settings: unknown key " + key + "." + core::one_line(field, 60) +
                          core::did_you_mean(field, {"shape", "gamma", "weight"}));
    }
  }
  return k;
}

void positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v)) throw SettingsError(std::string("filter settings: ") + name + " must be finite and > 0");
}
void non_negative(double v, const char* name) {
  if (!(v >= 0.0) || !std::isfinite(v)) throw SettingsError(std::string("filter settings: ") + name + " must be finite and >= 0");
}

}  // namespace

void FilterSettings::validate() const {
  positive(dt_s, "dt_s");
  const std::pair<const ClassK*, const char*> ks[] = {{&alpha_sem, "alpha_sem"}, {&alpha_env, "alpha_env"},
                                                      {&alpha_self, "alpha_self"}, {&alpha_lim, "alpha_lim"}};
  for (const auto& [k, name] : ks) {
    if (!k->valid()) throw SettingsError(std::string("filter settings: ") + name + " needs gamma > 0 and weight in (0, 1]");
  }
  if (!(caution_weight > 0.0 && caution_weight <= 1.0)) throw SettingsError("filter settings: caution_weight must lie in (0, 1]");
  non_negative(w_rot_constrained[0], "w_rot_constrained[0]");
  non_negative(w_rot_constrained[1], "w_rot_constrained[1]");
  non_negative(joint_margin_rad, "joint_margin_rad");
  if (joint_margin_rad >= 0.2) throw SettingsError("filter settings: joint_margin_rad must be < 0.2");
  if (!(velocity_scale > 0.0 && velocity_scale <= 1.0)) throw SettingsError("filter settings: velocity_scale must lie in (0, 1]");
  if (!(acceleration_scale >= 0.0 && acceleration_scale <= 1.0))
    throw SettingsError("filter settings: acceleration_scale must lie in [0, 1] (0: no bound)");
  non_negative(env_activation_m, "env_activation_m");
  non_negative(self_activation_m, "self_activation_m");
  positive(slack_linear_sem, "slack_linear_sem");
  positive(slack_quadratic_sem, "slack_quadratic_sem");
  positive(slack_linear_env, "slack_linear_env");
  positive(slack_quadratic_env, "slack_quadratic_env");
  if (qp_max_iterations < 10) throw SettingsError("filter settings: qp_max_iterations must be >= 10");
  if (sampling_corrections < 0 || sampling_corrections > 10) throw SettingsError("filter settings: sampling_corrections must lie in [0, 10]");
}

FilterSettings filter_settings_from_json(const json& j) {
  static const std::vector<std::string_view> kKeys = {
      "dt_s", "alpha_sem", "alpha_env", "alpha_self", "alpha_lim", "caution_weight", "w_rot_constrained",
      "joint_margin_rad", "velocity_scale", "env_activation_m", "self_activation_m", "slack_linear_sem",
      "slack_quadratic_sem", "slack_linear_env", "slack_quadratic_env", "held_points_semantic", "qp_max_iterations",
      "sampling_corrections"};
  if (!j.is_object()) throw SettingsError("filter settings: expected a JSON object");
  FilterSettings s;
  for (const auto& [key, value] : j.items()) {
    if (key == "dt_s") s.dt_s = number(j, key);
    else if (key == "alpha_sem") s.alpha_sem = class_k_from(j, key, s.alpha_sem);
    else if (key == "alpha_env") s.alpha_env = class_k_from(j, key, s.alpha_env);
    else if (key == "alpha_self") s.alpha_self = class_k_from(j, key, s.alpha_self);
    else if (key == "alpha_lim") s.alpha_lim = class_k_from(j, key, s.alpha_lim);
    else if (key == "caution_weight") s.caution_weight = number(j, key);
    else if (key == "w_rot_constrained") {
      if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
        throw SettingsError("filter settings: w_rot_constrained must be [w1, w2]");
      }
      s.w_rot_constrained = Eigen::Vector2d(value[0].get<double>(), value[1].get<double>());
    }
    else if (key == "joint_margin_rad") s.joint_margin_rad = number(j, key);
    else if (key == "velocity_scale") s.velocity_scale = number(j, key);
    else if (key == "acceleration_scale") s.acceleration_scale = number(j, key);
    else if (key == "env_activation_m") s.env_activation_m = number(j, key);
    else if (key == "self_activation_m") s.self_activation_m = number(j, key);
    else if (key == "slack_linear_sem") s.slack_linear_sem = number(j, key);
    else if (key == "slack_quadratic_sem") s.slack_quadratic_sem = number(j, key);
    else if (key == "slack_linear_env") s.slack_linear_env = number(j, key);
    else if (key == "slack_quadratic_env") s.slack_quadratic_env = number(j, key);
    else if (key == "held_points_semantic") {
      if (!value.is_boolean()) throw SettingsError("filter settings: held_points_semantic must be true or false");
      s.held_points_semantic = value.get<bool>();
    }
    else if (key == "qp_max_iterations") {
      if (!value.is_number_integer()) throw SettingsError("filter settings: qp_max_iterations must be an integer");
      s.qp_max_iterations = value.get<int>();
    }
    else if (key == "sampling_corrections") {
      if (!value.is_number_integer()) throw SettingsError("filter settings: sampling_corrections must be an integer");
      s.sampling_corrections = value.get<int>();
    }
    else throw SettingsError("filter settings: unknown key " + core::one_line(key, 60) + core::did_you_mean(key, kKeys));
  }
  s.validate();
  return s;
}

json to_json(const FilterSettings& s) {
  return {{"dt_s", s.dt_s},
          {"alpha_sem", class_k_json(s.alpha_sem)},
          {"alpha_env", class_k_json(s.alpha_env)},
          {"alpha_self", class_k_json(s.alpha_self)},
          {"alpha_lim", class_k_json(s.alpha_lim)},
          {"caution_weight", s.caution_weight},
          {"w_rot_constrained", {s.w_rot_constrained[0], s.w_rot_constrained[1]}},
          {"joint_margin_rad", s.joint_margin_rad},
          {"velocity_scale", s.velocity_scale}, {"acceleration_scale", s.acceleration_scale},
          {"env_activation_m", s.env_activation_m},
          {"self_activation_m", s.self_activation_m},
          {"slack_linear_sem", s.slack_linear_sem},
          {"slack_quadratic_sem", s.slack_quadratic_sem},
          {"slack_linear_env", s.slack_linear_env},
          {"slack_quadratic_env", s.slack_quadratic_env},
          {"held_points_semantic", s.held_points_semantic},
          {"qp_max_iterations", s.qp_max_iterations},
          {"sampling_corrections", s.sampling_corrections}};
}

}  // namespace semsafe::filter
