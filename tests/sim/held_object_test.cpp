// The held-object catalogue (models/held_objects.json): unknown keys, values no hand carries and
// malformed entries are one-line errors naming the catalogue file and the entry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/io.h"
#include "sim/held_object.h"
#include "sim/scene.h"
#include "support/test_data.h"

namespace semsafe::sim {
namespace {

using nlohmann::json;

// Points SEMSAFE_DATA_DIR at a temporary copy with its own catalogue for the test's lifetime.
class Catalogue : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* old = std::getenv("SEMSAFE_DATA_DIR");
    had_old_ = old != nullptr;
    if (had_old_) old_ = old;
    setenv("SEMSAFE_DATA_DIR", tmp_.path().c_str(), 1);
  }
  void TearDown() override {
    if (had_old_) setenv("SEMSAFE_DATA_DIR", old_.c_str(), 1);
    else unsetenv("SEMSAFE_DATA_DIR");
  }
  std::string path() const { return tmp_.path() + "/models/held_objects.json"; }
  void write(const std::string& text) const { core::write_file_atomic(path(), text); }
  void write(const json& j) const { write(j.dump()); }
  static json valid() {
    return json::parse(R"({"comment": "test", "objects": {"mug": {"mass_kg": 0.3,
        "parts": [{"name": "body", "type": "cylinder", "size": [0.04, 0.05], "pos": [0, 0, 0.02]}]}}})");
  }
  std::string error_loading(const std::string& name) const {
    try {
      load_held_object(name);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "";
  }
  void expect_error(const std::string& part) const {
    const std::string msg = error_loading("mug");
    EXPECT_EQ(msg.rfind(path() + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << "expected '" << part << "' in: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }

 private:
  test::TempDir tmp_;
  bool had_old_ = false;
  std::string old_;
};

TEST_F(Catalogue, AValidEntryLoads) {
  write(valid());
  EXPECT_EQ(error_loading("mug"), "");
  EXPECT_EQ(list_held_objects(), (std::vector<std::string>{"none", "mug"}));
}

TEST_F(Catalogue, UnknownKeysAreRefusedWithADidYouMean) {
  json j = valid();
  j["objects"]["mug"]["mass"] = 0.3;
  write(j);
  expect_error("held object 'mug': unknown key 'mass' (did you mean 'mass_kg'?)");
  j = valid();
  j["objetcs"] = json::object();
  write(j);
  expect_error("catalogue: unknown key 'objetcs' (did you mean 'objects'?)");
}

TEST_F(Catalogue, AMassBeyondTheFr3PayloadOrNegativeIsRefused) {
  json j = valid();
  j["objects"]["mug"]["mass_kg"] = 40;
  write(j);
  expect_error("field 'mass_kg' must lie in [0, 3]");
  j["objects"]["mug"]["mass_kg"] = -1;
  write(j);
  expect_error("field 'mass_kg' must lie in [0, 3]");
}

TEST_F(Catalogue, PartsTooBigOrTooFarFromTheHandAreRefused) {
  json j = valid();
  j["objects"]["mug"]["parts"][0]["size"] = {1.0, 0.05};
  write(j);
  expect_error("must lie in [0.001, 0.3] m");
  j = valid();
  j["objects"]["mug"]["parts"][0]["pos"] = {0, 0, 5};
  write(j);
  expect_error("parts[0]: 'pos' is more than 0.5 m from the TCP");
}

TEST_F(Catalogue, MalformedFilesNameTheCatalogue) {
  write(std::string(R"({"objects": {"mug": {"mass_kg": 1e999, "parts": []}}})"));
  expect_error("not valid JSON");
  write(std::string(R"([1, 2])"));
  expect_error("catalogue: must be a JSON object");
  write(std::string(R"({"objects": {"mug": "a mug"}})"));
  expect_error("held object 'mug': must be a JSON object");
  write(std::string(R"({"objects": {"none": {"parts": []}}})"));
  expect_error("must have 1 to 64 printable characters and not be 'none'");
}

TEST_F(Catalogue, ListingABadCatalogueIsAnErrorNamingItNotAJsonException) {
  write(std::string(R"({"objects": [1, 2]})"));
  try {
    list_held_objects();
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path() + ": missing object 'objects'");
  }
}

TEST(HeldCatalogue, AMistypedNameGetsTheClosestKnownOne) {
  try {
    load_held_object("cup of watr");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown held object 'cup of watr' (did you mean 'cup of water'?)"), std::string::npos)
        << e.what();
  }
  try {
    load_scene("kitchn");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scene 'kitchn' (did you mean 'kitchen'?)"), std::string::npos) << e.what();
  }
}

TEST(HeldCatalogue, TheRepositoryCatalogueIsWithinTheLimits) {
  for (const auto& name : list_held_objects()) EXPECT_NO_THROW(load_held_object(name)) << name;
}

}  // namespace
}  // namespace semsafe::sim
