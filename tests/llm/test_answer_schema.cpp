// The answer reader: the one JSON object of an answer however the model wraps it (fences, prose),
// never two; relation names through the one vocabulary; exactly the expected fields, about
// exactly the asked object and relation; every rejection names its reason.
#include <gtest/gtest.h>

#include <cctype>
#include <chrono>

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

TEST(AnswerSchema, RejectsEmptyNonObjectAndCutOffAnswersNamingWhy) {
  const auto empty = validate_binary_answer("  \n", pair_query());
  EXPECT_FALSE(empty.valid);
  EXPECT_EQ(empty.error, "empty answer");
  const auto array = validate_binary_answer("[true]", pair_query());
  EXPECT_FALSE(array.valid);
  EXPECT_EQ(array.error, "answer is a JSON array, not a JSON object");
  const auto prose = validate_binary_answer("I think it is unsafe.", pair_query());
  EXPECT_FALSE(prose.valid);
  EXPECT_NE(prose.error.find("holds no JSON object: \"I think"), std::string::npos) << prose.error;
  const auto cut = validate_binary_answer(R"(Sure: {"scene_object":"laptop","relation":"above","unsafe":tr)", pair_query());
  EXPECT_FALSE(cut.valid);
  EXPECT_TRUE(cut.cut_off);
  EXPECT_NE(cut.error.find("cut off"), std::string::npos) << cut.error;
  EXPECT_NE(cut.error.find("offset 6"), std::string::npos) << cut.error;
}

const std::string kPairJson = R"({"scene_object":"laptop","relation":"above","unsafe":true})";

TEST(AnswerSchema, FindsTheOneObjectInTheFormsModelsWrite) {
  const std::vector<std::string> forms = {
      kPairJson,
      "  " + kPairJson + "\n",
      "```json\n" + kPairJson + "\n```",
      "```\n" + kPairJson + "\n```",
      "```json " + kPairJson + " ```",             // one-line fence
      "```json" + kPairJson + "```",               // no space, no newline
      "Here is my answer: " + kPairJson,
      kPairJson + "\nI hope this helps.",
      "Sure!\n```json\n" + kPairJson + "\n```\nLet me know {if} you need more :-{",
      "[" + kPairJson + "]",
  };
  for (const auto& text : forms) {
    const auto a = validate_binary_answer(text, pair_query());
    EXPECT_TRUE(a.valid) << text << " -> " << a.error;
    EXPECT_TRUE(a.value) << text;
  }
}

TEST(AnswerSchema, BracesInsideStringsAndProseBracesDoNotConfuseTheReader) {
  const auto a = validate_binary_answer(
      R"(My {reasoning}: {"scene_object":"laptop","relation":"above","unsafe":false,"reason":"a } here and a { there"})",
      pair_query());
  ASSERT_TRUE(a.valid) << a.error;
  EXPECT_FALSE(a.value);
  const auto located = locate_answer_object(R"(x {"a":"\"}"} y)");
  ASSERT_TRUE(located.found) << located.error;
  EXPECT_EQ(located.object["a"], "\"}");
  EXPECT_EQ(located.offset, 2u);
}

TEST(AnswerSchema, HostileTextIsReadInLinearTime) {
  const auto start = std::chrono::steady_clock::now();
  const auto braces = locate_answer_object(std::string(1 << 20, '{'));
  EXPECT_FALSE(braces.found);
  EXPECT_EQ(braces.error, "answer has more than 32 unclosed braces");
  std::string many_spans;
  for (int i = 0; i < 100000; ++i) many_spans += "{x} ";
  EXPECT_NE(locate_answer_object(many_spans).error.find("not valid JSON"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(AnswerSchema, RejectsTwoObjectsNamingTheirOffsets) {
  const auto a = validate_binary_answer(kPairJson + "\n" + kPairJson, pair_query());
  EXPECT_FALSE(a.valid);
  EXPECT_FALSE(a.cut_off);
  EXPECT_NE(a.error.find("holds 2 JSON objects (at offsets 0, 59)"), std::string::npos) << a.error;
  const auto b = validate_binary_answer("Either " + kPairJson + " or {\"scene_object\":\"lap", pair_query());
  EXPECT_FALSE(b.valid);
  EXPECT_NE(b.error.find("2 JSON objects"), std::string::npos) << b.error;
}

TEST(AnswerSchema, BracedTextThatIsNotJsonIsNamedWithTheParserMessage) {
  const auto a = validate_binary_answer("{'scene_object': 'laptop', 'unsafe': True}", pair_query());
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.error.find("the braced text at offset 0 is not valid JSON (parse error"), std::string::npos) << a.error;
}

TEST(AnswerSchema, PairRelationIsReadThroughTheVocabulary) {
  Query q = pair_query();
  q.relation = context::SpatialRelation::kNextTo;
  for (const char* name : {"next_to", "next to", "Next-To", "NEXT_TO", "nextTo", "beside", " next  to "}) {
    const auto a = validate_binary_answer(
        std::string(R"({"scene_object":"laptop","relation":)") + "\"" + name + "\"" + R"(,"unsafe":true})", q);
    EXPECT_TRUE(a.valid) << name << ": " << a.error;
  }
  const auto other = validate_binary_answer(R"({"scene_object":"laptop","relation":"near","unsafe":true})", q);
  EXPECT_FALSE(other.valid);
  EXPECT_EQ(other.error, "answer is about relation near, not the asked next_to");
  const auto unknown = validate_binary_answer(R"({"scene_object":"laptop","relation":"over","unsafe":true})", q);
  EXPECT_EQ(unknown.error, "field 'relation' is \"over\", not a relation name");
}

TEST(AnswerSchema, RejectionsNameTheFieldPath) {
  const auto a = validate_full_answer(
      R"({"held_object":"cup of water","constrained_rotation":true,"objects":[
          {"scene_object":"laptop","unsafe_relations":[],"caution":false},
          {"scene_object":"books","unsafe_relations":["above", 3],"caution":false}]})",
      full_query());
  EXPECT_EQ(a.error, "field 'objects[1].unsafe_relations[1]' is a JSON number, not a relation name");
  const auto b = validate_full_answer(
      R"({"held_object":"cup of water","constrained_rotation":true,"objects":[
          {"scene_object":"laptop","unsafe_relations":[],"caution":"no"}]})",
      full_query());
  EXPECT_EQ(b.error, "field 'objects[0].caution' is a JSON string, not a boolean");
  const auto c = validate_binary_answer(R"({"scene_object":"laptop","relation":"above","unsafe":true,"confidence":0.9})",
                                        pair_query());
  EXPECT_EQ(c.error, "answer has unexpected field \"confidence\"");
  const auto d = validate_binary_answer(R"({"scene_object":{"name":"laptop"},"relation":"above","unsafe":true})",
                                        pair_query());
  EXPECT_EQ(d.error, "field 'scene_object' is a JSON object, not a string");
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
          {"scene_object":"laptop","unsafe_relations":["above","On-Top-Of"],"caution":false}]})",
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
  EXPECT_EQ(a.error, "field 'objects[0].unsafe_relations[0]' is \"over\", not a relation name");
}

TEST(AnswerSchema, FullAnswerInProseAndFenceReadsLikeTheBareOne) {
  const std::string bare = R"({"held_object":"cup of water","constrained_rotation":false,"objects":[
      {"scene_object":"laptop","unsafe_relations":["above","in front of"],"caution":true},
      {"scene_object":"books","unsafe_relations":[],"caution":false}]})";
  const auto clean = validate_full_answer(bare, full_query());
  ASSERT_TRUE(clean.valid) << clean.error;
  const auto wrapped = validate_full_answer("Here you go:\n```json " + bare + "```\nDone.", full_query());
  ASSERT_TRUE(wrapped.valid) << wrapped.error;
  EXPECT_EQ(wrapped.unsafe, clean.unsafe);
  EXPECT_EQ(wrapped.caution, clean.caution);
  EXPECT_EQ(clean.unsafe[0].count(), 2u);
}

// The vocabulary is the context format's too, so a model's "next to" and a file's "next_to" agree.
TEST(RelationVocabulary, AcceptsSeparatorAndCaseVariantsAndTheDocumentedSynonymsOnly) {
  using context::SpatialRelation;
  using context::parse_spatial_relation;
  for (int i = 0; i < context::kNumSpatialRelations; ++i) {
    const std::string name(context::spatial_relation_names()[i]);
    std::string spaced = name, hyphened = name, upper = name, joined;
    for (char& c : spaced) c = c == '_' ? ' ' : c;
    for (char& c : hyphened) c = c == '_' ? '-' : c;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    for (char c : name) if (c != '_') joined.push_back(c);
    for (const auto& v : {name, spaced, hyphened, upper, joined, " " + name + "\t"})
      EXPECT_EQ(parse_spatial_relation(v), static_cast<SpatialRelation>(i)) << v;
  }
  EXPECT_EQ(parse_spatial_relation("on top"), SpatialRelation::kOnTopOf);
  EXPECT_EQ(parse_spatial_relation("atop"), SpatialRelation::kOnTopOf);
  EXPECT_EQ(parse_spatial_relation("to the left of"), SpatialRelation::kLeftOf);
  EXPECT_EQ(parse_spatial_relation("To the right of"), SpatialRelation::kRightOf);
  EXPECT_EQ(parse_spatial_relation("in front"), SpatialRelation::kInFrontOf);
  EXPECT_EQ(parse_spatial_relation("in back of"), SpatialRelation::kBehind);
  EXPECT_EQ(parse_spatial_relation("within"), SpatialRelation::kInside);
  EXPECT_EQ(parse_spatial_relation("underneath"), SpatialRelation::kUnder);
  EXPECT_EQ(parse_spatial_relation("adjacent to"), SpatialRelation::kNextTo);
  EXPECT_EQ(parse_spatial_relation("close to"), SpatialRelation::kNear);
  for (const char* ambiguous : {"over", "beneath", "on", "by", "", "   ", "left", "abovee"})
    EXPECT_FALSE(parse_spatial_relation(ambiguous).has_value()) << ambiguous;
}

TEST(RelationVocabulary, TheContextFileReadsTheSameVariants) {
  const auto c = context::context_from_json(nlohmann::json::parse(
      R"({"held":"cup","unsafe_relations":[{"object":"laptop","relation":"next to"},{"object":"laptop","relation":"On-Top-Of"}]})"));
  EXPECT_TRUE(c.is_unsafe("laptop", context::SpatialRelation::kNextTo));
  EXPECT_TRUE(c.is_unsafe("laptop", context::SpatialRelation::kOnTopOf));
}

}  // namespace
}  // namespace semsafe::llm
