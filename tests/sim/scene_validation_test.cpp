// What a scene file may say: unknown keys are typos and get a did-you-mean, numbers JSON cannot
// hold (1e999) and values no tabletop or kitchen can hold (sim/scene_limits.h) are refused with a
// one-line message naming the file, the field and the limit, before MuJoCo ever sees them.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>

#include "sim/scene.h"
#include "sim/scene_limits.h"

namespace semsafe::sim {
namespace {

using nlohmann::json;

// A valid one-table, one-cup scene; each test breaks one thing.
json valid_scene() {
  return json::parse(R"({
    "name": "t", "description": "a table and a cup",
    "scan": {"lookat": [0.5, 0, 0.1], "distance_m": 1.5},
    "workspace": {"min": [-0.2, -0.8, 0], "max": [1, 0.8, 1.2]},
    "objects": [
      {"name": "table", "label": "table", "support": true, "pos": [0.5, 0, 0],
       "parts": [{"type": "box", "size": [0.4, 0.6, 0.02], "pos": [0, 0, -0.02], "collision": "top_plane"}]},
      {"name": "cup", "label": "cup", "pos": [0.5, 0.1, 0.05], "yaw_deg": 30, "randomize": {"xy_m": 0.02},
       "parts": [{"name": "body", "type": "cylinder", "size": [0.04, 0.05], "rgba": [1, 0, 0, 1]}]}]})");
}

// The SceneError message for the scene j (as file "x.json"), or "" when it loads.
std::string error_of(const json& j) {
  try {
    parse_scene(j.dump(), "scenes/x.json", 1);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const json& j, const std::string& part) {
  const std::string msg = error_of(j);
  EXPECT_EQ(msg.rfind("scenes/x.json: ", 0), 0u) << msg;
  EXPECT_NE(msg.find(part), std::string::npos) << "expected '" << part << "' in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(SceneValidation, TheValidSceneLoads) { EXPECT_EQ(error_of(valid_scene()), ""); }

TEST(SceneValidation, UnknownKeysAnywhereAreRefusedWithTheClosestKnownKey) {
  json j = valid_scene();
  j["descripton"] = "typo";
  expect_error(j, "scene: unknown key 'descripton' (did you mean 'description'?)");
  j = valid_scene();
  j["objects"][1]["supprt"] = true;
  expect_error(j, "objects[1]: unknown key 'supprt' (did you mean 'support'?)");
  j = valid_scene();
  j["objects"][1]["parts"][0]["colour"] = {1, 0, 0, 1};
  expect_error(j, "object 'cup' parts[0]: unknown key 'colour'");
  j = valid_scene();
  j["objects"][1]["randomize"]["xy"] = 0.1;
  expect_error(j, "randomize: unknown key 'xy' (did you mean 'xy_m'?)");
  j = valid_scene();
  j["scan"]["distance"] = 2.0;
  expect_error(j, "scan: unknown key 'distance' (did you mean 'distance_m'?)");
  j = valid_scene();
  j["workspace"]["maximum"] = {1, 1, 1};
  expect_error(j, "workspace: unknown key 'maximum'");
}

TEST(SceneValidation, AKeyWrittenTwiceIsRefusedNotSilentlyTheLastOne) {
  try {
    parse_scene(R"({"name":"t","name":"u","objects":[]})", "scenes/twice.json", 0);
    FAIL() << "the duplicate was accepted";
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(), "scenes/twice.json: key 'name' appears twice in one object");
  }
}

TEST(SceneValidation, ANumberJsonCannotHoldNamesTheFile) {
  const std::string text = R"({"name":"t","objects":[{"name":"a","label":"a","pos":[1e999,0,0],"parts":[{"type":"sphere","size":[0.1]}]}]})";
  try {
    parse_scene(text, "scenes/huge.json", 0);
    FAIL() << "1e999 was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scenes/huge.json: not valid JSON", 0), 0u) << e.what();
  }
}

TEST(SceneValidation, SizesBeyondAKitchenAreRefusedNamingTheLimit) {
  json j = valid_scene();
  j["objects"][1]["parts"][0]["size"] = {1e9, 0.05};
  expect_error(j, "'size' (half-extents) must lie in [0.001, 2] m");
  j["objects"][1]["parts"][0]["size"] = {-0.04, 0.05};
  expect_error(j, "'size' must be positive");
  j["objects"][1]["parts"][0]["size"] = {0.0001, 0.05};
  expect_error(j, "must lie in [0.001, 2] m");
}

TEST(SceneValidation, ObjectsFarFromTheRobotAreRefusedNamingTheLimit) {
  json j = valid_scene();
  j["objects"][1]["pos"] = {50, 0, 0};
  expect_error(j, "object 'cup': 'pos' is 50 m from the robot base, beyond the limit of 3 m");
  j = valid_scene();   // a part placed far from its object is as far from the robot
  j["objects"][1]["parts"][0]["pos"] = {0, 10, 0};
  expect_error(j, "object 'cup' parts[0]: the centre is");
  j = valid_scene();
  j["scan"]["lookat"] = {0, 0, 100};
  expect_error(j, "scan: 'lookat' is 100 m");
}

TEST(SceneValidation, AbsurdAnglesRandomisationAndColoursAreRefused) {
  json j = valid_scene();
  j["objects"][1]["yaw_deg"] = 1e12;
  expect_error(j, "field 'yaw_deg' must lie in [-360, 360]");
  j = valid_scene();
  j["objects"][1]["randomize"]["xy_m"] = -0.1;
  expect_error(j, "field 'xy_m' must lie in [0, 0.5]");
  j = valid_scene();
  j["objects"][1]["parts"][0]["rgba"] = {1, 0, 0, 7};
  expect_error(j, "'rgba' must be 4 numbers in [0, 1]");
  j = valid_scene();
  j["scan"]["distance_m"] = 1e6;
  expect_error(j, "field 'distance_m' must lie in [0, 10]");
  j = valid_scene();
  j["workspace"]["min"] = {2, 0, 0};
  expect_error(j, "workspace: 'min' must be below 'max'");
}

TEST(SceneValidation, WrongTypesAreOneLineErrorsNamingTheFieldNotJsonExceptions) {
  json j = valid_scene();
  j["objects"][1]["support"] = "yes";
  expect_error(j, "field 'support' must be true or false");
  j = valid_scene();
  j["objects"][1]["parts"][0]["rgba"] = {"red", 0, 0, 1};
  expect_error(j, "'rgba'");
  j = valid_scene();
  j["objects"][1]["parts"][0]["name"] = 7;
  expect_error(j, "field 'name' must be a string");
  j = valid_scene();
  j["objects"][1]["parts"][0]["collision"] = false;
  expect_error(j, "field 'collision' must be a string");
  j = valid_scene();
  j["objects"][1] = "cup";
  expect_error(j, "objects[1]: must be a JSON object");
}

TEST(SceneValidation, NamesAreShortAndPrintableSoMessagesStayOnOneLine) {
  json j = valid_scene();
  j["objects"][1]["name"] = "cup\nsecond line";
  expect_error(j, "holds a control character");
  j["objects"][1]["name"] = std::string(1000, 'c');
  expect_error(j, "must have 1 to 64 characters");
  j["objects"][1]["name"] = "";
  expect_error(j, "must have 1 to 64 characters");
}

TEST(SceneValidation, TwentyThousandObjectsAreRefusedAtOnceNamingTheCap) {
  json j = valid_scene();
  for (int i = 0; i < 20000; ++i)
    j["objects"].push_back({{"name", "o" + std::to_string(i)}, {"label", "cup"}, {"pos", {0.5, 0, 0.1}},
                            {"parts", {{{"type", "sphere"}, {"size", {0.01}}}}}});
  const auto start = std::chrono::steady_clock::now();
  expect_error(j, "'objects' has 20002 entries, more than the limit of 256");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

TEST(SceneValidation, TooManyPartsAreRefusedNamingTheCap) {
  json j = valid_scene();
  for (int i = 0; i < 100; ++i) j["objects"][1]["parts"].push_back({{"type", "sphere"}, {"size", {0.01}}});
  expect_error(j, "101 parts, more than the limit of 64");
  j = valid_scene();   // 20 objects of 60 parts: each within its cap, 1200 in all
  for (int i = 0; i < 20; ++i) {
    json o = {{"name", "o" + std::to_string(i)}, {"label", "cup"}, {"pos", {0.5, 0, 0.1}}, {"parts", json::array()}};
    for (int k = 0; k < 60; ++k) o["parts"].push_back({{"type", "sphere"}, {"size", {0.01}}});
    j["objects"].push_back(o);
  }
  expect_error(j, "more than the limit of 1024");
}

TEST(SceneValidation, EveryRepositorySceneIsWithinTheLimits) {
  for (const auto& name : list_scenes()) EXPECT_NO_THROW(load_scene(name, 3)) << name;
}

}  // namespace
}  // namespace semsafe::sim
