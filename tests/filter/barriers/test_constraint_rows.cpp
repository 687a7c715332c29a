// ConstraintRows: rows that cannot bind inside the velocity box are dropped; capacity is enforced.
#include "filter/barriers/constraint_rows.h"

#include <gtest/gtest.h>

#include <limits>

#include <stdexcept>

namespace semsafe::filter {
namespace {

const std::string kName = "h_lim_test";

ConstraintRows unit_box_rows(int capacity) {
  ConstraintRows rows;
  rows.reserve(capacity);
  rows.begin(-Eigen::Matrix<double, 7, 1>::Ones(), Eigen::Matrix<double, 7, 1>::Ones());
  return rows;
}

TEST(ConstraintRows, KeepsARowThatCanBindInsideTheBox) {
  ConstraintRows rows = unit_box_rows(4);
  EXPECT_TRUE(rows.append(RowVector7d::Unit(0), -0.5, {BarrierKind::kLimit, &kName, 0, 0.5, -1, -1}));
  EXPECT_EQ(rows.size(), 1);
  EXPECT_EQ(rows.rhs(0), -0.5);
  EXPECT_EQ(rows.info(0).name, &kName);
}

TEST(ConstraintRows, DropsARowThatHoldsEverywhereInTheBoxButCountsIt) {
  ConstraintRows rows = unit_box_rows(4);
  // u_0 + u_1 >= -2 holds for all u in [-1, 1]^7.
  RowVector7d a = RowVector7d::Zero();
  a[0] = a[1] = 1.0;
  EXPECT_FALSE(rows.append(a, -2.0, {BarrierKind::kLimit, &kName, 0, 1.0, -1, -1}));
  EXPECT_TRUE(rows.append(a, -1.9, {BarrierKind::kLimit, &kName, 0, 1.0, -1, -1}));
  EXPECT_EQ(rows.size(), 1);
  EXPECT_EQ(rows.candidates(), 2);
}

TEST(ConstraintRows, KeepsARowWithNaNSoTheSolverRejectsIt) {
  ConstraintRows rows = unit_box_rows(2);
  EXPECT_TRUE(rows.append(RowVector7d::Unit(0), NAN, {BarrierKind::kLimit, &kName, 0, NAN, -1, -1}));
}

// A far row of a thin object: enormous gradient, alpha(h) beyond its bound (+inf).
TEST(ConstraintRows, ARowWithMinusInfiniteRightHandSideIsDroppedWhateverItsGradient) {
  ConstraintRows rows = unit_box_rows(2);
  EXPECT_FALSE(rows.append(RowVector7d::Constant(1e20), -std::numeric_limits<double>::infinity(),
                           {BarrierKind::kEnvironment, &kName, 0, 1e19, -1, -1}));
  EXPECT_EQ(rows.size(), 0);
}

TEST(ConstraintRows, ThrowsRatherThanDropBeyondCapacity) {
  ConstraintRows rows = unit_box_rows(1);
  rows.append(RowVector7d::Unit(0), 0.5, {BarrierKind::kLimit, &kName, 0, 0.0, -1, -1});
  EXPECT_THROW(rows.append(RowVector7d::Unit(1), 0.5, {BarrierKind::kLimit, &kName, 0, 0.0, -1, -1}), std::length_error);
}

TEST(ConstraintRows, BeginForgetsThePreviousStep) {
  ConstraintRows rows = unit_box_rows(2);
  rows.append(RowVector7d::Unit(0), 0.5, {BarrierKind::kLimit, &kName, 0, 0.0, -1, -1});
  rows.begin(-Eigen::Matrix<double, 7, 1>::Ones(), Eigen::Matrix<double, 7, 1>::Ones());
  EXPECT_EQ(rows.size(), 0);
  EXPECT_EQ(rows.candidates(), 0);
}

}  // namespace
}  // namespace semsafe::filter
