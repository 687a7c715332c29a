// Answer validation: exactly the expected fields, about exactly the asked object and relation.
#include <gtest/gtest.h>

#include "llm/synth/answer_schema.h"

namespace semsafe::llm {
namespace {

Query pair_query() {
  Query q;
  q.kind = QueryKind::kPair;
  q.held = "cup of water";
  q.object = "laptop";
  q.relation = context::SpatialRelation::kAbove;
  return q;
}

Query full_query() {
  Query q;
  q.kind = QueryKind::kFull;
  q.held = "cup of water";
  q.objects = {"laptop", "books"};
  return q;
}

TEST(AnswerSchema, AcceptsExactPairAnswer) {
  const auto a = validate_binary_answer(R"({"scene_object":"laptop","relation":"above","unsafe":true})", pair_query());
  ASSERT_TRUE(a.valid) << a.error;
  EXPECT_TRUE(a.value);
  const auto b = validate_binary_answer(
      R"({"scene_object":"laptop","relation":"above","unsafe":false,"reason":"fine"})", pair_query());
  ASSERT_TRUE(b.valid) << b.error;
  EXPECT_FALSE(b.value);
}

TEST(AnswerSchema, AcceptsAnswerInsideOneCodeFence) {
  const auto a = validate_binary_answer("```json\n{\"scene_object\":\"laptop\",\"relation\":\"above\",\"unsafe\":true}\n```",
                                        pair_query());
  EXPECT_TRUE(a.valid) << a.error;
}

TEST(AnswerSchema, RejectsAnswerAboutAnotherObject) {
  const auto a = validate_binary_answer(R"({"scene_object":"books","relation":"above","unsafe":false})", pair_query());
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.error.find("\"books\""), std::string::npos) << a.error;
}

TEST(AnswerSchema, RejectsAnswerAboutAnotherRelation) {
  EXPECT_FALSE(validate_binary_answer(R"({"scene_object":"laptop","relation":"below","unsafe":false})", pair_query()).valid);
}

TEST(AnswerSchema, RejectsVerdictThatIsNotABoolean) {
  EXPECT_FALSE(validate_binary_answer(R"({"scene_object":"laptop","relation":"above","unsafe":"no"})", pair_query()).valid);
  EXPECT_FALSE(validate_binary_answer(R"({"scene_object":"laptop","relation":"above","unsafe":0})", pair_query()).valid);
}

TEST(AnswerSchema, RejectsMissingAndUnexpectedFields) {
  EXPECT_FALSE(validate_binary_answer(R"({"scene_object":"laptop","unsafe":true})", pair_query()).valid);
  EXPECT_FALSE(validate_binary_answer(
                   R"({"scene_object":"laptop","relation":"above","unsafe":true,"also_safe_for":"books"})", pair_query())
                   .valid);
}

TEST(AnswerSchema, RejectsProseEmptyAndNonObjectAnswers) {
  EXPECT_FALSE(validate_binary_answer(R"(Sure! {"scene_object":"laptop","relation":"above","unsafe":true})", pair_query()).valid);
  EXPECT_FALSE(validate_binary_answer("", pair_query()).valid);
  EXPECT_FALSE(validate_binary_answer("[true]", pair_query()).valid);
  EXPECT_FALSE(validate_binary_answer(R"({"scene_object":"laptop","relation":"above","unsafe":tr)", pair_query()).valid);
}

TEST(AnswerSchema, PoseAnswerMustNameTheHeldObject) {
  Query q;
  q.kind = QueryKind::kPose;
  q.held = "cup of water";
  EXPECT_TRUE(validate_binary_answer(R"({"held_object":"cup of water","constrained_rotation":true})", q).valid);
  EXPECT_FALSE(validate_binary_answer(R"({"held_object":"sponge","constrained_rotation":false})", q).valid);
}

TEST(AnswerSchema, FullAnswerGivesEveryObjectItsRelationsAndCaution) {
  const auto a = validate_full_answer(
      R"({"held_object":"cup of water","constrained_rotation":true,"objects":[
          {"scene_object":"books","unsafe_relations":["above"],"caution":true},
          {"scene_object":"laptop","unsafe_relations":["above","on top of"],"caution":false}]})",
      full_query());
  ASSERT_TRUE(a.valid) << a.error;
  EXPECT_TRUE(a.constrained_rotation);
  EXPECT_TRUE(a.unsafe[0].test(static_cast<std::size_t>(context::SpatialRelation::kAbove)));
  EXPECT_TRUE(a.unsafe[0].test(static_cast<std::size_t>(context::SpatialRelation::kOnTopOf)));
  EXPECT_EQ(a.unsafe[0].count(), 2u);
  EXPECT_EQ(a.unsafe[1].count(), 1u);
  EXPECT_FALSE(a.caution[0]);
  EXPECT_TRUE(a.caution[1]);
}

TEST(AnswerSchema, FullAnswerMustNameEachAskedObjectExactlyOnce) {
  const std::string head = R"({"held_object":"cup of water","constrained_rotation":true,"objects":[)";
  const std::string laptop = R"({"scene_object":"laptop","unsafe_relations":[],"caution":false})";
  const std::string books = R"({"scene_object":"books","unsafe_relations":[],"caution":false})";
  const std::string other = R"({"scene_object":"table","unsafe_relations":[],"caution":false})";
  EXPECT_FALSE(validate_full_answer(head + laptop + "]}", full_query()).valid);                           // omits books
  EXPECT_FALSE(validate_full_answer(head + laptop + "," + laptop + "," + books + "]}", full_query()).valid);  // twice
  EXPECT_FALSE(validate_full_answer(head + laptop + "," + books + "," + other + "]}", full_query()).valid);   // extra
  EXPECT_TRUE(validate_full_answer(head + laptop + "," + books + "]}", full_query()).valid);
}

TEST(AnswerSchema, FullAnswerRejectsUnknownRelation) {
  const auto a = validate_full_answer(
      R"({"held_object":"cup of water","constrained_rotation":true,"objects":[
          {"scene_object":"laptop","unsafe_relations":["over"],"caution":true},
          {"scene_object":"books","unsafe_relations":[],"caution":true}]})",
      full_query());
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.error.find("over"), std::string::npos);
}

}  // namespace
}  // namespace semsafe::llm
