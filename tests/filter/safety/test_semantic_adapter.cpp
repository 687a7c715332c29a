// The semantic-context adapter: rows per unsafe relation, caution class-K, rotation weights.
#include "filter/semantic_adapter.h"

#include <gtest/gtest.h>

#include <random>

#include "filter_test_scene.h"

namespace semsafe::filter {
namespace {

using namespace testing;

TEST(SemanticAdapter, OneSemanticEnvelopePerUnsafeRelationNamedObjectRelation) {
  const FilterSettings s;
  const FilterScene scene = laptop_books_scene(s);
  ASSERT_EQ(scene.semantic.size(), 2u);
  EXPECT_EQ(scene.semantic[0].name, "laptop_above");
  EXPECT_EQ(scene.semantic[1].name, "laptop_around");
  EXPECT_EQ(scene.environment.size(), 3u);
}

TEST(SemanticAdapter, CautionScalesTheClassKOfThatObjectsRows) {
  const FilterSettings s;
  const FilterScene scene = laptop_books_scene(s);
  EXPECT_DOUBLE_EQ(scene.semantic[0].alpha(2.0), 1.0);   // h^2/4 for the laptop
  EXPECT_DOUBLE_EQ(scene.environment[1].alpha.weight, s.caution_weight);   // laptop
  EXPECT_DOUBLE_EQ(scene.environment[2].alpha.weight, 1.0);               // books: no caution
}

TEST(SemanticAdapter, RotationWeightsFollowTheContext) {
  const FilterSettings s;
  context::SemanticContext c = cup_of_water_context();
  EXPECT_EQ(rotation_weights(c, s), s.w_rot_constrained);
  c.rotation = context::Rotation::kFree;
  EXPECT_EQ(rotation_weights(c, s), Eigen::Vector2d::Zero());
}

TEST(SemanticAdapter, HeldObjectSpheresCoverItsBoxAndCornersAreSemanticPoints) {
  const HeldObject knife = make_held_object("knife", {{Eigen::Vector3d(0.13, 0, 0), Eigen::Vector3d(0.08, 0.002, 0.015)}});
  EXPECT_EQ(knife.points_tcp.size(), 8u);
  EXPECT_GT(knife.spheres.size(), 3u);   // a row of spheres along the blade, not one big ball
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p = Eigen::Vector3d(0.13, 0, 0) + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(Eigen::Vector3d(0.08, 0.002, 0.015));
    const bool covered = std::any_of(knife.spheres.begin(), knife.spheres.end(),
                                     [&](const HeldSphere& s) { return (p - s.center_tcp).norm() <= s.radius + 1e-12; });
    EXPECT_TRUE(covered) << p.transpose();
  }
}

}  // namespace
}  // namespace semsafe::filter
