// build_envelopes: semantic envelopes from the context, environment envelopes for every object.
#include "envelopes/build_envelopes.h"

#include <gtest/gtest.h>

#include "envelope_test_util.h"
#include "envelopes/bounding_fitter.h"

namespace semsafe::envelopes {
namespace {

using context::SpatialRelation;
using testing::box_surface;

std::vector<ObjectPoints> laptop_books_table() {
  return {
      {"table", "table", true, {box_surface(Eigen::Vector3d(0.45, 0, -0.02), Eigen::Vector3d(0.6, 0.75, 0.02), 0.05)}},
      {"laptop", "laptop", false,
       {box_surface(Eigen::Vector3d(0.5, -0.2, 0.009), Eigen::Vector3d(0.16, 0.11, 0.009), 0.02),
        box_surface(Eigen::Vector3d(0.5, -0.063, 0.119), Eigen::Vector3d(0.16, 0.005, 0.105), 0.02)}},
      {"books", "books", false, {box_surface(Eigen::Vector3d(0.5, 0.25, 0.05), Eigen::Vector3d(0.12, 0.085, 0.05), 0.02)}},
  };
}

context::SemanticContext cup_of_water() {
  context::SemanticContext c;
  c.held = "cup of water";
  c.unsafe_relations = {{"laptop", SpatialRelation::kAbove}, {"Laptop", SpatialRelation::kAround}};
  c.caution = {{"laptop", true}, {"books", false}};
  c.rotation = context::Rotation::kConstrained;
  return c;
}

TEST(BuildEnvelopes, EveryObjectGetsAnEnvironmentEnvelopeWithOneMemberPerPart) {
  const Envelopes e = build_envelopes(laptop_books_table(), cup_of_water(), Workspace{}, BoundingSuperquadricFitter());
  ASSERT_EQ(e.environment.size(), 3u);
  EXPECT_EQ(e.environment[0].object, "table");
  EXPECT_EQ(e.environment[1].members.size(), 2u);
  EXPECT_EQ(e.environment[2].members.size(), 1u);
}

TEST(BuildEnvelopes, UnsafeRelationsOfTheContextBecomeNamedSemanticEnvelopes) {
  const Envelopes e = build_envelopes(laptop_books_table(), cup_of_water(), Workspace{}, BoundingSuperquadricFitter());
  ASSERT_EQ(e.semantic.size(), 2u);   // labels match case-insensitively: "Laptop" around
  EXPECT_EQ(e.semantic[0].name(), "laptop_above");
  EXPECT_EQ(e.semantic[1].name(), "laptop_around");
  EXPECT_EQ(e.semantic[0].members.size(), 2u);   // keyboard and screen
  // The column above the keyboard is unsafe; the books are not.
  const auto inside = [](const SemanticEnvelope& s, const Eigen::Vector3d& x) {
    return std::any_of(s.members.begin(), s.members.end(), [&](const auto& m) { return m.contains(x); });
  };
  EXPECT_TRUE(inside(e.semantic[0], Eigen::Vector3d(0.5, -0.2, 0.5)));
  EXPECT_FALSE(inside(e.semantic[0], Eigen::Vector3d(0.5, 0.25, 0.3)));
}

TEST(BuildEnvelopes, CautionFlagFollowsTheContext) {
  const Envelopes e = build_envelopes(laptop_books_table(), cup_of_water(), Workspace{}, BoundingSuperquadricFitter());
  EXPECT_TRUE(e.semantic[0].caution);
  EXPECT_TRUE(e.environment[1].caution);
  EXPECT_FALSE(e.environment[2].caution);
}

TEST(BuildEnvelopes, UnmentionedObjectGetsNoSemanticEnvelope) {
  const Envelopes e = build_envelopes(laptop_books_table(), cup_of_water(), Workspace{}, BoundingSuperquadricFitter());
  for (const auto& s : e.semantic) EXPECT_NE(s.object, "books");
  context::SemanticContext empty;
  EXPECT_TRUE(build_envelopes(laptop_books_table(), empty, Workspace{}, BoundingSuperquadricFitter()).semantic.empty());
}

TEST(BuildEnvelopes, EveryInstanceOfALabelGetsItsOwnEnvelope) {
  auto objects = laptop_books_table();
  objects.push_back({"books_2", "books", false, {box_surface(Eigen::Vector3d(0.8, 0.4, 0.05), Eigen::Vector3d(0.1, 0.08, 0.05))}});
  context::SemanticContext c;
  c.unsafe_relations = {{"books", SpatialRelation::kOnTopOf}};
  const Envelopes e = build_envelopes(objects, c, Workspace{}, BoundingSuperquadricFitter());
  ASSERT_EQ(e.semantic.size(), 2u);
  EXPECT_EQ(e.semantic[0].name(), "books_on_top_of");
  EXPECT_EQ(e.semantic[1].name(), "books_2_on_top_of");
}

TEST(BuildEnvelopes, SupportTopIsTheTableSurfaceUnderTheObject) {
  const auto objects = laptop_books_table();
  EXPECT_NEAR(support_top_below(objects[2], objects, Workspace{}), 0.0, 1e-12);
  ObjectPoints floating{"lamp", "lamp", false, {box_surface(Eigen::Vector3d(2.0, 2.0, 0.5), Eigen::Vector3d::Constant(0.05))}};
  EXPECT_EQ(support_top_below(floating, objects, Workspace{}), Workspace{}.min.z());
}

TEST(BuildEnvelopes, RejectsABadPartNamingTheObject) {
  auto objects = laptop_books_table();
  objects[2].parts[0].resize(3);
  try {
    build_envelopes(objects, cup_of_water(), Workspace{}, BoundingSuperquadricFitter());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("books"), std::string::npos) << e.what();
  }
}

TEST(BuildEnvelopes, RejectsDuplicateObjectNames) {
  auto objects = laptop_books_table();
  objects.push_back(objects[2]);
  EXPECT_THROW(build_envelopes(objects, cup_of_water(), Workspace{}, BoundingSuperquadricFitter()), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::envelopes
