// SemanticBarrier: h = g - 1 of the TCP (and held points) against each member of an envelope.
#include "filter/barriers/semantic_barrier.h"

#include <gtest/gtest.h>

#include "barrier_test_util.h"

namespace semsafe::filter {
namespace {

using testing::rows_at;
using testing::to_vector;

// A box-like region right below the TCP at ready (TCP at (0.307, 0, 0.487)).
geometry::Superquadric region_below_ready() {
  geometry::Superquadric s;
  s.center = Eigen::Vector3d(0.31, 0.0, 0.25);
  s.scale = Eigen::Vector3d(0.15, 0.15, 0.15);
  s.eps1 = s.eps2 = 0.25;
  return s;
}

TEST(SemanticBarrier, OneRowPerMemberNamedAfterTheEnvelope) {
  geometry::Superquadric second = region_below_ready();
  second.center.y() = 0.3;
  SemanticBarrier barrier({{"laptop_above", {region_below_ready(), second}, ClassK{}}}, HeldObject{});
  ASSERT_EQ(barrier.num_groups(), 1);
  EXPECT_EQ(barrier.group_names()[0], "h_sem_laptop_above");
  const auto rows = rows_at(barrier, to_vector(fr3::kReady));
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows.count("h_sem_laptop_above_m0"));
  EXPECT_TRUE(rows.count("h_sem_laptop_above_m1"));
}

TEST(SemanticBarrier, ValueIsGMinusOneAtTheTcp) {
  SemanticBarrier barrier({{"laptop_above", {region_below_ready()}, ClassK{}}}, HeldObject{});
  const auto rows = rows_at(barrier, to_vector(fr3::kReady));
  Fr3Kinematics kin;
  kin.update(to_vector(fr3::kReady));
  const double expected = region_below_ready().inside_outside(kin.origin(kFrameTcp)) - 1.0;
  EXPECT_DOUBLE_EQ(rows.at("h_sem_laptop_above").h, expected);
  EXPECT_GT(expected, 0.0);
}

TEST(SemanticBarrier, RightHandSideIsMinusAlphaOfH) {
  const ClassK alpha{ClassKShape::kQuadratic, 1.0, 0.25};
  SemanticBarrier barrier({{"laptop_above", {region_below_ready()}, alpha}}, HeldObject{});
  const auto row = rows_at(barrier, to_vector(fr3::kReady)).at("h_sem_laptop_above");
  EXPECT_DOUBLE_EQ(row.b, -alpha(row.h));
}

TEST(SemanticBarrier, RowIsTheJointSpaceGradientOfH) {
  SemanticBarrier barrier({{"laptop_above", {region_below_ready()}, ClassK{}}}, HeldObject{});
  testing::expect_rows_match_finite_differences(barrier, to_vector(fr3::kReady), 1e-5);
}

TEST(SemanticBarrier, HeldObjectPointsGetTheirOwnRows) {
  HeldObject cup;
  cup.name = "cup of water";
  cup.points_tcp = {Eigen::Vector3d(0, 0, 0.05), Eigen::Vector3d(0.03, 0, 0.08)};
  SemanticBarrier barrier({{"laptop_above", {region_below_ready()}, ClassK{}}}, cup);
  const auto rows = rows_at(barrier, to_vector(fr3::kReady), cup);
  EXPECT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows.count("h_sem_laptop_above_held1"));
  // The held points hang below the TCP (TCP z points down at ready): closer to the region.
  EXPECT_LT(rows.at("h_sem_laptop_above_held0").h, rows.at("h_sem_laptop_above").h);
  testing::expect_rows_match_finite_differences(barrier, to_vector(fr3::kReady), 1e-5, cup);
}

TEST(SemanticBarrier, GroupReportsTheSmallestMemberValue) {
  geometry::Superquadric far = region_below_ready();
  far.center.y() = 2.0;
  SemanticBarrier barrier({{"laptop_above", {far, region_below_ready()}, ClassK{}}}, HeldObject{});
  std::vector<double> groups;
  const auto rows = rows_at(barrier, to_vector(fr3::kReady), {}, &groups);
  // The far member (2 m away) has alpha beyond its bound: its row can never bind and is not offered.
  EXPECT_EQ(rows.count("h_sem_laptop_above_m0"), 0u);
  EXPECT_DOUBLE_EQ(groups[0], rows.at("h_sem_laptop_above_m1").h);
  EXPECT_DOUBLE_EQ(testing::evaluate_at(barrier, to_vector(fr3::kReady))[0], groups[0]);
}

TEST(SemanticBarrier, RejectsAnInvalidMemberNamingTheEnvelope) {
  geometry::Superquadric bad = region_below_ready();
  bad.scale.x() = -1.0;
  try {
    SemanticBarrier barrier({{"laptop_above", {bad}, ClassK{}}}, HeldObject{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("laptop_above"), std::string::npos);
  }
}

}  // namespace
}  // namespace semsafe::filter
