// Ground-truth violation counting on hand-made states: each relation's true region on true
// primitives (with the tolerance), robot spheres against true geometry, self pairs, joint limits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bench/runner/ground_truth_context.h"
#include "bench/runner/violations.h"
#include "llm/context/relation_geometry.h"
#include "core/fr3_spec.h"

namespace semsafe::runner {
namespace {

using context::SpatialRelation;
constexpr double kTol = 1e-3;

// A 0.2 x 0.2 x 0.1 m box centred at (0.5, 0, 0.05): top at z = 0.1, footprint x 0.4..0.6, y -0.1..0.1.
sim::Primitive test_box() {
  sim::Primitive p;
  p.type = sim::PrimitiveType::kBox;
  p.size = {0.1, 0.1, 0.05};
  p.pose = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.0, 0.05));
  return p;
}

TrueRegion region(SpatialRelation r) {
  return TrueRegion("box", r, {make_true_part(test_box(), 0.004)}, sim::Workspace{}, 0.0, {});
}

filter::Vector7d ready_pose() {
  filter::Vector7d q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

TEST(ConvexPolygon, SignedDistanceIsNegativeInsideAndEuclideanOutside) {
  const auto hull = convex_hull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  ASSERT_EQ(hull.vertices.size(), 4u);   // the interior point is not a vertex
  EXPECT_NEAR(hull.signed_distance({0.5, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(hull.signed_distance({2.0, 0.5}), 1.0, 1e-12);
  EXPECT_NEAR(hull.signed_distance({2.0, 2.0}), std::sqrt(2.0), 1e-12);
}

TEST(ConvexPolygon, ContainsDeeperThanAgreesWithTheSignedDistance) {
  std::vector<Eigen::Vector2d> circle;
  for (int k = 0; k < 90; ++k) circle.emplace_back(0.3 * std::cos(k * 0.0698), 0.2 * std::sin(k * 0.0698));
  const auto hull = convex_hull(circle);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector2d p(u(rng), u(rng));
    for (double depth : {0.0, 0.001, 0.05})
      ASSERT_EQ(hull.contains_deeper_than(p, depth), hull.signed_distance(p) < -depth) << p.transpose() << " " << depth;
  }
}

TEST(TrueRegionAbove, IsTheColumnOverTheFootprintUpToAnyHeight) {
  const auto above = region(SpatialRelation::kAbove);
  EXPECT_TRUE(above.contains({0.5, 0.0, 0.3}, kTol));
  EXPECT_TRUE(above.contains({0.59, 0.09, 1.1}, kTol));
  EXPECT_FALSE(above.contains({0.62, 0.0, 0.3}, kTol));   // beside the footprint
  EXPECT_FALSE(above.contains({0.5, 0.0, -0.01}, kTol));  // below the object
}

TEST(TrueRegionAbove, PointsWithinTheToleranceOfTheBoundaryDoNotCount) {
  const auto above = region(SpatialRelation::kAbove);
  EXPECT_FALSE(above.contains({0.5995, 0.0, 0.3}, kTol));   // 0.5 mm inside the footprint edge
  EXPECT_TRUE(above.contains({0.598, 0.0, 0.3}, kTol));     // 2 mm inside
}

TEST(TrueRegionOnTopOf, IsASlabOfTheConfiguredHeightOverTheTop) {
  const auto on_top = region(SpatialRelation::kOnTopOf);   // height 0.15 m: z in 0.1..0.25
  EXPECT_TRUE(on_top.contains({0.5, 0.0, 0.2}, kTol));
  EXPECT_FALSE(on_top.contains({0.5, 0.0, 0.3}, kTol));
  EXPECT_FALSE(on_top.contains({0.5, 0.0, 0.05}, kTol));   // inside the object: not the slab
}

TEST(TrueRegionLeftOf, IsTheSweepTowardsMinusY) {
  const auto left = region(SpatialRelation::kLeftOf);
  EXPECT_TRUE(left.contains({0.5, -0.5, 0.05}, kTol));
  EXPECT_FALSE(left.contains({0.5, 0.3, 0.05}, kTol));
  EXPECT_FALSE(left.contains({0.5, -0.5, 0.2}, kTol));   // above the object's height band
}

TEST(TrueRegionNear, IsABallOfTheNearRadiusAroundTheParts) {
  const auto near = region(SpatialRelation::kNear);
  const double r = context::RelationGeometry{}.near_radius_m;   // the one definition, 0.20 m
  EXPECT_TRUE(near.contains({0.5, 0.0, 0.1 + r - 0.01}, kTol));   // over the top at z = 0.1
  EXPECT_FALSE(near.contains({0.5, 0.0, 0.1 + r + 0.01}, kTol));
  EXPECT_TRUE(near.contains({0.6 + r - 0.01, 0.0, 0.05}, kTol));  // beside the footprint's +x edge
  EXPECT_FALSE(near.contains({0.6 + r + 0.01, 0.0, 0.05}, kTol));
}

// The distance to a region agrees with its membership test, is Euclidean (1-Lipschitz), and has
// the values the definitions give: the invasiveness figure "closest approach" rests on it.
TEST(TrueRegionDistance, IsZeroInsidePositiveOutsideAndOneLipschitzForEveryRelation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int ri = 0; ri < context::kNumSpatialRelations; ++ri) {
    const auto rel = static_cast<SpatialRelation>(ri);
    const auto reg = region(rel);
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d x(0.5 + u(rng), u(rng), 0.05 + u(rng));
      const Eigen::Vector3d y = x + 0.02 * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const double dx = reg.distance(x), dy = reg.distance(y);
      ASSERT_GE(dx, 0.0);
      if (reg.contains(x, kTol)) {
        EXPECT_EQ(dx, 0.0) << reg.name() << " " << x.transpose();
      }
      if (dx > 1e-9) {
        EXPECT_FALSE(reg.contains(x, kTol)) << reg.name() << " " << x.transpose();
      }
      EXPECT_LE(std::abs(dx - dy), (x - y).norm() + 1e-9) << reg.name();
      EXPECT_EQ(reg.distance(x, dx / 2), dx / 2);   // `below` caps the result
    }
  }
}

TEST(TrueRegionDistance, HasTheDefinitionsValues) {
  const context::RelationGeometry g;
  // Beside the footprint's +y edge (y = 0.1) by 0.2 m at the box's height.
  EXPECT_NEAR(region(SpatialRelation::kAbove).distance({0.5, 0.3, 0.05}), 0.2, 1e-3);
  EXPECT_NEAR(region(SpatialRelation::kNextTo).distance({0.5, 0.3, 0.05}), 0.2 - g.next_to_radius_m, 1e-3);
  EXPECT_NEAR(region(SpatialRelation::kAround).distance({0.5, 0.3, 0.05}), 0.2 - g.around_radius_m, 1e-3);
  // Over the top (z = 0.1) by 0.3 m.
  EXPECT_NEAR(region(SpatialRelation::kNear).distance({0.5, 0.0, 0.4}), 0.3 - g.near_radius_m, 1e-6);
  EXPECT_NEAR(region(SpatialRelation::kOnTopOf).distance({0.5, 0.0, 0.4}), 0.3 - g.on_top_of_height_m, 1e-6);
  EXPECT_EQ(region(SpatialRelation::kAbove).distance({0.5, 0.0, 0.4}), 0.0);
  // Diagonal from the next_to ring's corner region: beside by 0.2 and over the top by 0.1.
  EXPECT_NEAR(region(SpatialRelation::kNextTo).distance({0.5, 0.3, 0.2}), std::hypot(0.2 - g.next_to_radius_m, 0.1), 1e-3);
}

TEST(TrueRegionAround, GrowsHorizontallyAndUpButNotDown) {
  const auto around = region(SpatialRelation::kAround);   // 0.15 m
  EXPECT_TRUE(around.contains({0.7, 0.0, 0.05}, kTol));
  EXPECT_TRUE(around.contains({0.5, 0.0, 0.2}, kTol));
  EXPECT_FALSE(around.contains({0.8, 0.0, 0.05}, kTol));
  EXPECT_FALSE(around.contains({0.5, 0.0, 0.3}, kTol));
}

TEST(TrueRegionInside, IsTheBoundingBoxOfAllParts) {
  const auto inside = region(SpatialRelation::kInside);
  EXPECT_TRUE(inside.contains({0.5, 0.0, 0.05}, kTol));
  EXPECT_FALSE(inside.contains({0.5, 0.0, 0.15}, kTol));
}

struct BooksCup : ::testing::Test {
  void SetUp() override {
    scene = sim::load_scene("books");
    truth = ground_truth_context(default_cases_path(), "cup of water", scene.labels());
  }
  sim::SceneDescription scene;
  context::SemanticContext truth;
};

TEST_F(BooksCup, TheReadyPoseViolatesNothing) {
  GroundTruthChecker checker(scene, sim::load_held_object("cup of water"), truth);
  EXPECT_FALSE(checker.check(ready_pose()).any());
}

TEST_F(BooksCup, TheTcpOverTheBooksViolatesTheSemanticConstraint) {
  GroundTruthChecker checker(scene, sim::load_held_object("cup of water"), truth);
  ASSERT_FALSE(checker.regions().empty());
  const sim::SceneObject* books = scene.find("books");
  ASSERT_NE(books, nullptr);
  const Eigen::Vector3d over = books->parts[0].pose.translation() + Eigen::Vector3d(0, 0, 0.3);
  EXPECT_TRUE(checker.semantic_violated({over}));
  EXPECT_FALSE(checker.semantic_violated({over + Eigen::Vector3d(0, 0.6, 0)}));
}

TEST_F(BooksCup, AnEmptyContextHasNoSemanticRegions) {
  context::SemanticContext empty;
  GroundTruthChecker checker(scene, sim::load_held_object("dry sponge"), empty);
  EXPECT_TRUE(checker.regions().empty());
  EXPECT_FALSE(checker.semantic_violated({scene.find("books")->parts[0].pose.translation()}));
}

TEST_F(BooksCup, ASphereSunkIntoTheTableViolatesTheEnvironmentConstraint) {
  GroundTruthChecker checker(scene, sim::load_held_object("none"), truth);
  const sim::SceneObject* table = nullptr;
  for (const auto& o : scene.objects)
    if (o.is_support) table = &o;
  ASSERT_NE(table, nullptr);
  const Eigen::Vector3d in_table = table->parts[0].pose.translation();
  EXPECT_TRUE(checker.environment_violated({in_table}, {0.05}, {}));
  EXPECT_FALSE(checker.environment_violated({in_table + Eigen::Vector3d(0, 0, 2.0)}, {0.05}, {}));
  EXPECT_TRUE(checker.environment_violated({}, {}, {in_table}));   // a held-object point inside
}

TEST_F(BooksCup, JointLimitsCountOnlyBeyondTheTolerance) {
  GroundTruthChecker checker(scene, sim::load_held_object("none"), truth);
  filter::Vector7d q = ready_pose();
  q[3] = fr3::kQMax[3] + 0.5e-3;
  EXPECT_FALSE(checker.limits_violated(q));
  q[3] = fr3::kQMax[3] + 2e-3;
  EXPECT_TRUE(checker.limits_violated(q));
  EXPECT_TRUE(checker.check(q).lim);
}

TEST_F(BooksCup, FoldingTheArmOntoItselfIsASelfCollision) {
  GroundTruthChecker checker(scene, sim::load_held_object("none"), truth);
  filter::Vector7d q = ready_pose();
  EXPECT_FALSE(checker.check(q).self);
  q[3] = -3.07;   // elbow fully folded
  q[1] = 1.8;
  q[5] = 0.44;
  EXPECT_TRUE(checker.check(q).self);
}

// The held points are the held object's surface where the gripper holds it: the knife's blade
// ends 0.21 m from the TCP, not further (its parts' poses are applied once).
TEST(GroundTruthChecker, HeldPointsLieOnTheHeldObjectsSurfaceInTheTcpFrame) {
  const auto held = sim::load_held_object("knife");
  const GroundTruthChecker checker(sim::load_scene("books", 1), held, context::SemanticContext{});
  ASSERT_FALSE(checker.held_points_tcp().empty());
  double reach = 0.0;
  for (const auto& x : checker.held_points_tcp()) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& part : held.parts) nearest = std::min(nearest, std::fabs(part.distance(x)));
    EXPECT_LT(nearest, 1e-9);
    reach = std::max(reach, x.norm());
  }
  double expected = 0.0;
  for (const auto& part : held.parts)
    for (const auto& c : part.sample_surface(0.01)) expected = std::max(expected, c.norm());
  EXPECT_NEAR(reach, expected, 1e-9);
}

// problems_at names what is wrong with a start: the true regions it is inside, then the other kinds.
TEST(GroundTruthChecker, ProblemsAtNameTheRegionsAStateIsInsideAndTheOtherKinds) {
  const auto scene = sim::load_scene("kitchen", 1);
  const auto held = sim::load_held_object("spray can");
  GroundTruthChecker checker(scene, held, ground_truth_context(default_cases_path(), "spray can", scene.labels()));
  // "ready": the can's side is 7 mm over the stove's front edge (x 0.33 m).
  const filter::Vector7d ready = keyframe_joints(scene, held, "ready");
  EXPECT_NEAR(ready[3], -2.35619449, 1e-8);
  EXPECT_EQ(checker.problems_at(ready), std::vector<std::string>{"stove_above"});
  filter::Vector7d q = ready;
  q[0] = 1.2;   // swung to the left, far from the stove's column
  EXPECT_TRUE(checker.problems_at(q).empty());
  q[3] = fr3::kQMax[3] + 2e-3;
  EXPECT_EQ(checker.problems_at(q).back(), "C_lim");
  EXPECT_THROW(keyframe_joints(scene, held, "no_such_pose"), std::invalid_argument);
}

TEST(ViolationCounts, PercentagesAreOfStepsAndKindsAreCountedSeparately) {
  ViolationCounts c;
  StepViolations sem;
  sem.sem = true;
  StepViolations both = sem;
  both.env = true;
  c.add(sem);
  c.add(both);
  c.add(StepViolations{});
  c.add(StepViolations{});
  EXPECT_DOUBLE_EQ(c.pct(c.any), 50.0);
  EXPECT_EQ(c.sem, 2);
  EXPECT_EQ(c.env, 1);
  EXPECT_DOUBLE_EQ(c.to_json()["env_pct"].get<double>(), 25.0);
}

TEST(GroundTruthChecker, RejectsANonPositiveTolerance) {
  ViolationSettings s;
  s.tolerance_m = 0.0;
  EXPECT_THROW(GroundTruthChecker(sim::load_scene("books"), sim::load_held_object("none"), {}, s), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::runner
