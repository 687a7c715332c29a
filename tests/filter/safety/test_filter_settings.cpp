// FilterSettings JSON round trip and errors that name the field.
#include "filter/filter_settings.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace semsafe::filter {
namespace {

TEST(FilterSettings, DefaultsAreThePapersClassKFunctions) {
  const FilterSettings s;
  EXPECT_EQ(s.alpha_sem.shape, ClassKShape::kQuadratic);
  EXPECT_DOUBLE_EQ(s.alpha_sem(2.0), 4.0);
  EXPECT_DOUBLE_EQ(s.alpha_sem.with_weight(s.caution_weight)(2.0), 1.0);   // h^2 / 4
  EXPECT_NO_THROW(s.validate());
}

TEST(FilterSettings, JsonRoundTripKeepsEveryField) {
  FilterSettings s;
  s.dt_s = 0.01;
  s.alpha_env = {ClassKShape::kLinear, 3.0, 0.5};
  s.w_rot_constrained = Eigen::Vector2d(10, 20);
  s.held_points_semantic = false;
  s.qp_max_iterations = 77;
  const FilterSettings back = filter_settings_from_json(to_json(s));
  EXPECT_EQ(to_json(back), to_json(s));
  EXPECT_EQ(back.alpha_env.shape, ClassKShape::kLinear);
  EXPECT_EQ(back.w_rot_constrained, Eigen::Vector2d(10, 20));
}

TEST(FilterSettings, MissingKeysKeepDefaults) {
  const FilterSettings s = filter_settings_from_json(nlohmann::json::parse(R"({"alpha_sem":{"gamma":2}})"));
  EXPECT_EQ(s.alpha_sem.gamma, 2.0);
  EXPECT_EQ(s.alpha_sem.shape, ClassKShape::kQuadratic);
  EXPECT_EQ(s.dt_s, FilterSettings{}.dt_s);
}

TEST(FilterSettings, ErrorsNameTheOffendingField) {
  const auto message = [](const char* text) {
    try {
      filter_settings_from_json(nlohmann::json::parse(text));
    } catch (const SettingsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"dt":0.1})").find("unknown key dt"), std::string::npos);
  EXPECT_NE(message(R"({"alpha_self":{"shape":"cubic"}})").find("alpha_self.shape"), std::string::npos);
  EXPECT_NE(message(R"({"caution_weight":0})").find("caution_weight"), std::string::npos);
  EXPECT_NE(message(R"({"dt_s":"fast"})").find("dt_s"), std::string::npos);
  EXPECT_NE(message(R"({"w_rot_constrained":[1]})").find("w_rot_constrained"), std::string::npos);
}

}  // namespace
}  // namespace semsafe::filter
