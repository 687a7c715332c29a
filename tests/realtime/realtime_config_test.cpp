// Configuration of the real-time layer and the real robot: each mistake is a one-line ConfigError
// naming where and what, raised before anything moves.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "robot/backend_config.h"

namespace semsafe::robot {
namespace {

std::string error_of(const nlohmann::json& j) {
  try {
    parse_backend_config(j, "run.json robot");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const nlohmann::json& j, const std::string& fragment) {
  const std::string msg = error_of(j);
  EXPECT_NE(msg.find(fragment), std::string::npos) << "message: '" << msg << "'";
  EXPECT_NE(msg.find("run.json robot"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
}

const nlohmann::json kFranka = {{"backend", "franka"}, {"robot_ip", "172.16.0.2"}};

nlohmann::json franka_with(const char* key, nlohmann::json value) {
  nlohmann::json j = kFranka;
  j[key] = std::move(value);
  return j;
}

TEST(RealtimeConfig, DefaultsAreFiftyMillisecondWatchdogNinetyPercentMarginAndRamp) {
  const auto c = parse_backend_config(kFranka, "robot");
  EXPECT_EQ(c.realtime.watchdog_s, 0.05);
  EXPECT_EQ(c.realtime.limit_margin, 0.9);
  EXPECT_EQ(c.realtime.velocity_scale, 1.0);
  EXPECT_EQ(c.realtime.interpolation, realtime::Interpolation::kRamp);
  EXPECT_EQ(c.realtime.filter_rate_hz, 45.0);  // the control rate is the filter's rate
  EXPECT_FALSE(c.realtime.in_simulation);
}

TEST(RealtimeConfig, ReadsEveryField) {
  auto j = franka_with("realtime", {{"watchdog_s", 0.03}, {"limit_margin", 0.8}, {"velocity_scale", 0.2},
                                    {"interpolation", "hold"}});
  j["control_rate_hz"] = 100;
  const auto c = parse_backend_config(j, "robot");
  EXPECT_EQ(c.realtime.watchdog_s, 0.03);
  EXPECT_EQ(c.realtime.limit_margin, 0.8);
  EXPECT_EQ(c.realtime.velocity_scale, 0.2);
  EXPECT_EQ(c.realtime.interpolation, realtime::Interpolation::kHold);
  EXPECT_EQ(c.realtime.filter_rate_hz, 100.0);
}

TEST(RealtimeConfig, WatchdogThatIsNotPositiveIsAnError) {
  expect_error(franka_with("realtime", {{"watchdog_s", 0}}), "'watchdog_s'");
  expect_error(franka_with("realtime", {{"watchdog_s", -0.05}}), "'watchdog_s'");
  expect_error(franka_with("realtime", {{"watchdog_s", "50 ms"}}), "'watchdog_s'");
}

TEST(RealtimeConfig, WatchdogShorterThanOneFilterPeriodIsAnError) {
  auto j = franka_with("realtime", {{"watchdog_s", 0.01}});  // 45 Hz: 22 ms between commands
  expect_error(j, "shorter than one filter period");
}

TEST(RealtimeConfig, FilterFasterThanTheOneKilohertzLayerIsAnErrorForFranka) {
  auto j = kFranka;
  j["control_rate_hz"] = 2000;
  j["physics_rate_hz"] = 4000;
  expect_error(j, "(0, 1000]");
}

TEST(RealtimeConfig, MarginScaleAndInterpolationAreChecked) {
  expect_error(franka_with("realtime", {{"limit_margin", 1.5}}), "'limit_margin'");
  expect_error(franka_with("realtime", {{"velocity_scale", 0}}), "'velocity_scale'");
  expect_error(franka_with("realtime", {{"interpolation", "cubic"}}), "'interpolation'");
  expect_error(franka_with("realtime", {{"watchdog", 0.05}}), "unknown key 'watchdog'");
}

TEST(RealtimeConfig, SimulatedLayerNeedsWholeMillisecondPhysics) {
  expect_error({{"realtime", {{"enabled", true}}}, {"physics_rate_hz", 1500}}, "multiple of 1000");
}

TEST(FrankaSettings, DefaultsAreLibfrankasExampleThresholdsAndNoExtraLoad) {
  const auto c = parse_backend_config(kFranka, "robot");
  EXPECT_EQ(c.franka.collision.upper_torque_nm, (Joints{20, 20, 18, 18, 16, 14, 12}));
  EXPECT_EQ(c.franka.load.mass_kg, 0.0);
  EXPECT_TRUE(c.franka.enforce_realtime);
}

TEST(FrankaSettings, ReadsCollisionThresholdsLoadAndGripper) {
  const auto c = parse_backend_config(
      franka_with("franka", {{"collision", {{"lower_torque_nm", {10, 10, 10, 10, 8, 8, 8}},
                                            {"upper_torque_nm", {30, 30, 28, 28, 24, 20, 18}},
                                            {"lower_force_n", {10, 10, 10, 12, 12, 12}},
                                            {"upper_force_n", {30, 30, 30, 35, 35, 35}}}},
                             {"load", {{"mass_kg", 0.35}, {"com_m", {0, 0, 0.12}}, {"inertia_kgm2", {1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3}}}},
                             {"gripper", {{"grasp_force_n", 30}}},
                             {"enforce_realtime", false}}),
      "robot");
  EXPECT_EQ(c.franka.collision.lower_torque_nm[4], 8);
  EXPECT_EQ(c.franka.collision.upper_force_n[3], 35);
  EXPECT_EQ(c.franka.load.mass_kg, 0.35);
  EXPECT_EQ(c.franka.load.com_m[2], 0.12);
  EXPECT_EQ(c.franka.load.inertia_kgm2[8], 1e-3);
  EXPECT_EQ(c.franka.gripper.grasp_force_n, 30);
  EXPECT_FALSE(c.franka.enforce_realtime);
}

TEST(FrankaSettings, BadThresholdsAndLoadsAreErrorsNamingTheField) {
  expect_error(franka_with("franka", {{"collision", {{"upper_torque_nm", {20, 20}}}}}), "'upper_torque_nm'");
  expect_error(franka_with("franka", {{"collision", {{"lower_force_n", {20, 20, 20, 25, 25, -1}}}}}), "'lower_force_n'");
  expect_error(franka_with("franka", {{"collision", {{"lower_torque_nm", {90, 20, 18, 18, 16, 14, 12}}}}}),
               "lower_torque_nm[0] exceeds upper_torque_nm");
  expect_error(franka_with("franka", {{"load", {{"mass_kg", 12}}}}), "'mass_kg'");
  expect_error(franka_with("franka", {{"load", {{"com_m", {0, 0}}}}}), "'com_m'");
  expect_error(franka_with("franka", {{"gripper", {{"grasp_force_n", 500}}}}), "'grasp_force_n'");
  expect_error(franka_with("franka", {{"speed", 1}}), "unknown key 'speed'");
}

TEST(BackendSelection, UnknownBackendAndMissingRobotIpAreErrors) {
  expect_error({{"backend", "ur5"}}, "unknown backend 'ur5'");
  expect_error({{"backend", "franka"}}, "needs 'robot_ip'");
}

TEST(BackendSelection, FrankaWithoutRobotIpIsRefusedByTheFactoryToo) {
  BackendConfig c;
  c.backend = "franka";
  EXPECT_THROW(make_backend(c, nullptr), ConfigError);
}

#ifndef SEMSAFE_TEST_HAVE_LIBFRANKA
TEST(BackendSelection, FrankaInABuildWithoutLibfrankaIsAClearError) {
  BackendConfig c = parse_backend_config(kFranka, "robot");
  try {
    make_backend(c, nullptr);
    FAIL() << "make_backend accepted 'franka' without libfranka";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("libfranka was not found"), std::string::npos) << e.what();
  }
}
#endif

}  // namespace
}  // namespace semsafe::robot
