// The did-you-mean helper every configuration and scene reader uses for unknown keys, and the
// quoting that keeps a message on one line whatever a file holds.
#include <gtest/gtest.h>

#include "core/key_check.h"

namespace semsafe::core {
namespace {

TEST(EditDistance, CountsSingleByteEdits) {
  EXPECT_EQ(edit_distance("steps", "steps"), 0u);
  EXPECT_EQ(edit_distance("stepz", "steps"), 1u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(ClosestKey, SuggestsTyposAndCutShortKeysButNotStrangers) {
  const std::vector<std::string_view> known = {"steps", "operator", "adversarial_speed_m_s", "log_steps"};
  EXPECT_EQ(closest_key("stepz", known), "steps");
  EXPECT_EQ(closest_key("opertor", known), "operator");
  EXPECT_EQ(closest_key("adversarial_speed", known), "adversarial_speed_m_s");
  EXPECT_EQ(closest_key("mass", {"mass_kg", "parts"}), "mass_kg");
  EXPECT_EQ(closest_key("colour", known), std::nullopt);
  EXPECT_EQ(closest_key("ab", {"xy"}), std::nullopt);
}

TEST(UnknownKeyMessage, NamesTheKeyAndTheGuessOrTheKnownKeys) {
  EXPECT_EQ(unknown_key_message("stepz", {"steps", "operator"}), "unknown key 'stepz' (did you mean 'steps'?)");
  EXPECT_EQ(unknown_key_message("zzz", {"steps", "operator"}), "unknown key 'zzz' (known: steps, operator)");
}

TEST(UnknownKeyIn, FindsTheFirstUnknownKeyOfAnObject) {
  EXPECT_EQ(unknown_key_in(nlohmann::json{{"steps", 3}}, {"steps"}), std::nullopt);
  EXPECT_EQ(unknown_key_in(nlohmann::json{{"steps", 3}, {"stesp", 1}}, {"steps"}),
            "unknown key 'stesp' (did you mean 'steps'?)");
  EXPECT_EQ(unknown_key_in(nlohmann::json::array(), {"steps"}), std::nullopt);
}

TEST(ParseJsonStrict, AKeyWrittenTwiceInOneObjectIsAnErrorNotTheLastValue) {
  EXPECT_EQ(parse_json_strict(R"({"a": {"steps": 1}, "b": {"steps": 2}})")["b"]["steps"], 2);
  try {
    parse_json_strict(R"({"episode": {"steps": 10, "log_steps": true, "steps": 20}})");
    FAIL() << "the duplicate was accepted";
  } catch (const DuplicateKeyError& e) {
    EXPECT_STREQ(e.what(), "key 'steps' appears twice in one object");
  }
  EXPECT_THROW(parse_json_strict("{\"a\": "), nlohmann::json::parse_error);
}

TEST(JsonDepth, CountsNestingWithoutRecursion) {
  EXPECT_EQ(json_depth(nlohmann::json(3)), 1u);
  EXPECT_EQ(json_depth(nlohmann::json::parse(R"({"a": [1, {"b": []}]})")), 4u);
  const std::size_t deep = 300000;   // recursing this deep would overflow the stack
  EXPECT_EQ(json_depth(nlohmann::json::parse(std::string(deep, '[') + std::string(deep, ']'))), deep);
}

TEST(OneLine, EscapesControlCharactersAndShortensLongText) {
  EXPECT_EQ(one_line("a\nb\tc\x01"), "a\\nb\\tc\\x01");
  EXPECT_EQ(one_line(std::string(500, 'x'), 10), std::string(10, 'x') + "...");
  const std::string key(100000, 'k');   // a hostile key stays a short message
  EXPECT_LT(unknown_key_message(key + "\n", {"steps"}).size(), 200u);
}

}  // namespace
}  // namespace semsafe::core
