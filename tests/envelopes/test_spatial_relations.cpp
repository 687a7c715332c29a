// The twelve spatial relations: for each, a point in the relation's region is inside the fitted
// envelope, a point clearly outside is not, and the object itself is enclosed where implied.
#include "envelopes/spatial_relations.h"

#include <gtest/gtest.h>

#include "envelope_test_util.h"
#include "envelopes/bounding_fitter.h"

namespace semsafe::envelopes {
namespace {

using context::SpatialRelation;
using testing::box_surface;

// A box of books on a table (top at z = 0) in the default workspace [-0.2,1]x[-0.8,0.8]x[0,1.2].
const Eigen::Vector3d kCenter(0.5, 0.2, 0.05);
const Eigen::Vector3d kHalf(0.1, 0.08, 0.05);

struct Region {
  geometry::SuperquadricUnion members;
  bool contains(const Eigen::Vector3d& x) const {
    return std::any_of(members.begin(), members.end(), [&](const auto& s) { return s.contains(x); });
  }
};

Region region(SpatialRelation r, const std::vector<PointSet>& parts, double support_z = 0.0) {
  const BoundingSuperquadricFitter fitter;
  Region out;
  for (const PointSet& m : relation_point_sets(r, parts, Workspace{}, support_z)) out.members.push_back(fitter.fit(m, 0.02));
  return out;
}

Region region(SpatialRelation r) { return region(r, {box_surface(kCenter, kHalf)}); }

void expect_encloses_object(const Region& reg) {
  for (const auto& p : box_surface(kCenter, kHalf, 0.04)) EXPECT_TRUE(reg.contains(p)) << p.transpose();
}

TEST(SpatialRelations, AboveIsTheColumnUpToTheWorkspaceTop) {
  const Region r = region(SpatialRelation::kAbove);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.6)));
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.45, 0.25, 1.15)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.45, 0.5)));   // beside the column
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.8, 0.2, 0.1)));
  expect_encloses_object(r);
}

TEST(SpatialRelations, BelowIsTheColumnDownToTheWorkspaceBottom) {
  const std::vector<PointSet> shelf = {box_surface(Eigen::Vector3d(0.5, 0.2, 0.6), kHalf)};
  const Region r = region(SpatialRelation::kBelow, shelf);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.1)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.8)));   // above it
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, -0.2, 0.3)));
  for (const auto& p : shelf[0]) EXPECT_TRUE(r.contains(p));
}

TEST(SpatialRelations, UnderStopsAtTheSupportSurface) {
  // A wall cabinet over a counter whose top is at z = 0.3.
  const std::vector<PointSet> cabinet = {box_surface(Eigen::Vector3d(0.5, 0.0, 0.9), Eigen::Vector3d(0.15, 0.3, 0.1))};
  const Region r = region(SpatialRelation::kUnder, cabinet, 0.3);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.1, 0.5)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.1, 0.15)));   // below the counter top (+ margin)
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.1, 1.1)));    // above the cabinet
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.9, 0.1, 0.5)));
  for (const auto& p : cabinet[0]) EXPECT_TRUE(r.contains(p));
}

TEST(SpatialRelations, AroundHoldsTheSurroundingsAndTheSpaceJustAbove) {
  const Region r = region(SpatialRelation::kAround);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5 + 0.1 + 0.13, 0.2, 0.05)));   // 13 cm beside
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.2 - 0.08 - 0.13, 0.05)));
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.1 + 0.12)));          // 12 cm above the top
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.6)));                 // well above
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5 + 0.1 + 0.35, 0.2, 0.05)));   // 35 cm beside
  expect_encloses_object(r);
}

TEST(SpatialRelations, NearIsABallAroundTheObjectInAllDirections) {
  const Region r = region(SpatialRelation::kNear);
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0.1 + 0.09, 0, 0), Eigen::Vector3d(0, -0.08 - 0.09, 0),
                                        Eigen::Vector3d(0, 0, 0.05 + 0.09), Eigen::Vector3d(0.1 + 0.06, 0.08 + 0.06, 0)}) {
    EXPECT_TRUE(r.contains(kCenter + offset)) << offset.transpose();
  }
  EXPECT_FALSE(r.contains(kCenter + Eigen::Vector3d(0, 0, 0.05 + 0.25)));
  EXPECT_FALSE(r.contains(kCenter + Eigen::Vector3d(0.1 + 0.25, 0, 0)));
  expect_encloses_object(r);
}

TEST(SpatialRelations, NextToIsTheRingBesideAtTheSameHeight) {
  const Region r = region(SpatialRelation::kNextTo);
  const double radius = RelationSettings{}.next_to_radius_m;
  EXPECT_TRUE(r.contains(kCenter + Eigen::Vector3d(0.1 + 0.9 * radius, 0, 0)));
  EXPECT_TRUE(r.contains(kCenter + Eigen::Vector3d(0, 0.08 + 0.9 * radius, 0.03)));
  EXPECT_FALSE(r.contains(kCenter + Eigen::Vector3d(0, 0, 0.05 + 0.1)));   // above: not next to
  EXPECT_FALSE(r.contains(kCenter + Eigen::Vector3d(0.1 + 0.4, 0, 0)));
  expect_encloses_object(r);
}

// The documented closure near => around => next_to (llm/context/relation_geometry.h): with the
// default radii every point of a narrower region lies in the wider one, so an unsafe wider region
// never leaves a narrower one unguarded.
TEST(SpatialRelations, NearContainsAroundWhichContainsNextTo) {
  const Region near = region(SpatialRelation::kNear), around = region(SpatialRelation::kAround),
               next_to = region(SpatialRelation::kNextTo);
  const RelationSettings s;
  EXPECT_GE(s.near_radius_m, s.around_radius_m);
  EXPECT_GE(s.around_radius_m, s.next_to_radius_m);
  // Probe points on the true (unfitted) regions: beside the object at its height for next_to,
  // beside and over the top for around.
  for (double f : {0.2, 0.5, 0.95}) {
    const Eigen::Vector3d beside = kCenter + Eigen::Vector3d(kHalf.x() + f * s.next_to_radius_m, 0, 0);
    EXPECT_TRUE(around.contains(beside)) << f;
    EXPECT_TRUE(next_to.contains(beside)) << f;
    const Eigen::Vector3d over = kCenter + Eigen::Vector3d(0, 0, kHalf.z() + f * s.around_radius_m);
    EXPECT_TRUE(around.contains(over)) << f;
    EXPECT_TRUE(near.contains(over)) << f;
    EXPECT_TRUE(near.contains(kCenter + Eigen::Vector3d(0, -kHalf.y() - f * s.around_radius_m, 0))) << f;
  }
}

TEST(SpatialRelations, LeftOfSweepsAlongMinusYToTheWorkspaceBoundary) {
  const Region r = region(SpatialRelation::kLeftOf);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, -0.7, 0.05)));
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.0, 0.05)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.5, 0.05)));   // the other side
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, -0.5, 0.4)));   // above the swept band
  expect_encloses_object(r);
}

TEST(SpatialRelations, RightOfSweepsAlongPlusY) {
  const Region r = region(SpatialRelation::kRightOf);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.75, 0.05)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, -0.1, 0.05)));
  expect_encloses_object(r);
}

TEST(SpatialRelations, InFrontOfSweepsTowardsTheRobot) {
  const Region r = region(SpatialRelation::kInFrontOf);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.0, 0.2, 0.05)));
  EXPECT_TRUE(r.contains(Eigen::Vector3d(-0.15, 0.2, 0.05)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.8, 0.2, 0.05)));
  expect_encloses_object(r);
}

TEST(SpatialRelations, BehindSweepsAwayFromTheRobot) {
  const Region r = region(SpatialRelation::kBehind);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.95, 0.2, 0.05)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.2, 0.2, 0.05)));
  expect_encloses_object(r);
}

TEST(SpatialRelations, InsideHoldsTheCavityOfAHollowObject) {
  // A microwave-like shell: bottom, top, two side walls and a back wall around an open cavity.
  const Eigen::Vector3d c(0.6, 0.4, 0.15);
  const std::vector<PointSet> shell = {
      box_surface(c + Eigen::Vector3d(0, 0, -0.135), Eigen::Vector3d(0.2, 0.25, 0.015)),
      box_surface(c + Eigen::Vector3d(0, 0, 0.135), Eigen::Vector3d(0.2, 0.25, 0.015)),
      box_surface(c + Eigen::Vector3d(0, 0.235, 0), Eigen::Vector3d(0.2, 0.015, 0.12)),
      box_surface(c + Eigen::Vector3d(0, -0.235, 0), Eigen::Vector3d(0.2, 0.015, 0.12)),
      box_surface(c + Eigen::Vector3d(0.185, 0, 0), Eigen::Vector3d(0.015, 0.22, 0.12))};
  const Region r = region(SpatialRelation::kInside, shell);
  EXPECT_EQ(r.members.size(), 1u);
  EXPECT_TRUE(r.contains(c));
  EXPECT_TRUE(r.contains(c + Eigen::Vector3d(-0.15, 0.15, 0.08)));   // near the open front
  EXPECT_FALSE(r.contains(c + Eigen::Vector3d(-0.35, 0, 0)));         // in front of the opening
  EXPECT_FALSE(r.contains(c + Eigen::Vector3d(0, 0, 0.3)));
}

TEST(SpatialRelations, OnTopOfIsASlabOverTheTopFaceOnly) {
  const Region r = region(SpatialRelation::kOnTopOf);
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.1 + 0.05)));
  EXPECT_TRUE(r.contains(Eigen::Vector3d(0.45, 0.15, 0.1 + 0.13)));
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.1 + 0.4)));     // above the slab
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.5, 0.2, 0.02)));          // the object's lower half
  EXPECT_FALSE(r.contains(Eigen::Vector3d(0.75, 0.2, 0.15)));         // beside
}

TEST(SpatialRelations, OneMemberPerPartExceptInside) {
  const std::vector<PointSet> two = {box_surface(kCenter, kHalf), box_surface(kCenter + Eigen::Vector3d(0, 0.3, 0), kHalf)};
  for (SpatialRelation r : {SpatialRelation::kAbove, SpatialRelation::kAround, SpatialRelation::kLeftOf, SpatialRelation::kOnTopOf}) {
    EXPECT_EQ(relation_point_sets(r, two, Workspace{}, 0.0).size(), 2u);
  }
  EXPECT_EQ(relation_point_sets(SpatialRelation::kInside, two, Workspace{}, 0.0).size(), 1u);
}

TEST(SpatialRelations, RejectsNegativeRadiiAndNonUnitDirections) {
  RelationSettings bad;
  bad.near_radius_m = -0.1;
  EXPECT_THROW(relation_point_sets(SpatialRelation::kNear, {box_surface(kCenter, kHalf)}, Workspace{}, 0.0, bad), std::invalid_argument);
  RelationSettings skew;
  skew.left = Eigen::Vector3d(0, -2, 0);
  EXPECT_THROW(relation_point_sets(SpatialRelation::kLeftOf, {box_surface(kCenter, kHalf)}, Workspace{}, 0.0, skew), std::invalid_argument);
}

}  // namespace
}  // namespace semsafe::envelopes
