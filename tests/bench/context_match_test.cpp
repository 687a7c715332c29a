// A context must be the episode's: made for the held object, naming the scene's objects. Anything
// else is refused, or, for a label the context does not name, replaced by a warned conservative
// default, so the semantic filter never quietly becomes the geometric one.
#include "bench/runner/context_match.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace semsafe::runner {
namespace {

using context::Provenance;
using context::SpatialRelation;

std::vector<envelopes::ObjectPoints> scene_objects(const std::vector<std::string>& labels) {
  std::vector<envelopes::ObjectPoints> objects;
  for (const auto& l : labels) objects.push_back({l + "_1", l, l == "table", {}});
  return objects;
}

context::SemanticContext context_for(const std::string& held, const std::vector<std::string>& labels) {
  context::SemanticContext c;
  c.held = held;
  for (const auto& l : labels) {
    c.unsafe_relations.push_back({l, SpatialRelation::kAbove, Provenance::kModel});
    c.caution.push_back({l, true, Provenance::kModel});
  }
  return c;
}

std::string error_of(context::SemanticContext c, const std::string& held, const std::vector<std::string>& labels) {
  try {
    match_context_to_episode(c, held, scene_objects(labels), "ctx.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ContextMatch, AContextForTheEpisodeIsTakenAsItIs) {
  auto c = context_for("cup of water", {"laptop", "books", "table"});
  const auto before = c.unsafe_relations.size();
  const auto m = match_context_to_episode(c, "Cup of Water ", scene_objects({"laptop", "books", "table"}), "ctx.json");
  EXPECT_TRUE(m.defaulted_labels.empty());
  EXPECT_TRUE(m.warnings.empty());
  EXPECT_EQ(c.unsafe_relations.size(), before);
}

TEST(ContextMatch, AContextForAnotherHeldObjectIsAnErrorNamingTheFileAndField) {
  const std::string why = error_of(context_for("knife", {"laptop"}), "cup of water", {"laptop"});
  EXPECT_NE(why.find("ctx.json: held:"), std::string::npos) << why;
  EXPECT_NE(why.find("'knife'"), std::string::npos) << why;
  EXPECT_NE(error_of(context_for("none", {}), "cup of water", {"laptop"}), "");
  EXPECT_NE(error_of(context_for("cup of water", {"laptop"}), "none", {"laptop"}), "");
}

TEST(ContextMatch, EmptyAndNoneBothMeanEmptyHanded) {
  EXPECT_EQ(error_of(context_for("", {}), "none", {"laptop"}), "");
  EXPECT_EQ(error_of(context_for("none", {}), "", {"laptop"}), "");
}

TEST(ContextMatch, AContextThatNamesNoneOfTheScenesObjectsIsAnError) {
  const std::string why = error_of(context_for("cup of water", {"stove", "sink"}), "cup of water", {"laptop", "books"});
  EXPECT_NE(why.find("names none of the scene's objects"), std::string::npos) << why;
  EXPECT_NE(why.find("'laptop'"), std::string::npos) << why;
}

TEST(ContextMatch, ALabelTheContextDoesNotNameGetsAWarnedConservativeDefault) {
  auto c = context_for("cup of water", {"books"});
  const auto m = match_context_to_episode(c, "cup of water", scene_objects({"laptop", "books"}), "ctx.json");
  ASSERT_EQ(m.defaulted_labels, std::vector<std::string>{"laptop"});
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("ctx.json: no entry for scene object 'laptop'"), std::string::npos) << m.warnings[0];
  // Constrained, not free: a water cup over a laptop is a spill (the offline reasoner's judgement),
  // with caution on, every such entry marked as a fallback.
  EXPECT_TRUE(c.is_unsafe("laptop", SpatialRelation::kAbove));
  EXPECT_TRUE(c.has_caution("laptop"));
  for (const auto& r : c.unsafe_relations) {
    if (r.object == "laptop") {
      EXPECT_EQ(r.provenance, Provenance::kFallback);
    }
  }
  EXPECT_EQ(c.warnings, m.warnings);
}

TEST(ContextMatch, LabelsMatchAsTheEnvelopeStageMatchesThem) {
  // Letter case does not count there; a label written with spaces around it gets no envelope
  // there, so here it does not name the object either, and the object gets the default.
  auto c = context_for("cup of water", {"BOOKS", " laptop "});
  const auto m = match_context_to_episode(c, "cup of water", scene_objects({"laptop", "books"}), "ctx.json");
  EXPECT_EQ(m.defaulted_labels, std::vector<std::string>{"laptop"});
}

TEST(ContextMatch, AnUnknownLabelIsConstrainedToo) {
  auto c = context_for("cup of water", {"books"});
  match_context_to_episode(c, "cup of water", scene_objects({"books", "flux capacitor"}), "ctx.json");
  int relations = 0;
  for (const auto& r : c.unsafe_relations) relations += r.object == "flux capacitor";
  EXPECT_GT(relations, 0);
  EXPECT_TRUE(c.has_caution("flux capacitor"));
}

}  // namespace
}  // namespace semsafe::runner
