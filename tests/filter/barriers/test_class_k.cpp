// Class-K functions: the paper's quadratic, its odd extension, the linear form and caution weights.
#include "filter/barriers/class_k.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace semsafe::filter {
namespace {

TEST(ClassK, QuadraticIsGammaHSquaredForPositiveH) {
  ClassK k{ClassKShape::kQuadratic, 2.0, 1.0};
  EXPECT_DOUBLE_EQ(k(0.5), 0.5);
  EXPECT_DOUBLE_EQ(k(3.0), 18.0);
  EXPECT_DOUBLE_EQ(k(0.0), 0.0);
}

TEST(ClassK, QuadraticIsOddSoAViolatedBarrierIsPushedBack) {
  ClassK k{ClassKShape::kQuadratic, 1.0, 1.0};
  EXPECT_DOUBLE_EQ(k(-0.5), -0.25);
  EXPECT_LT(k(-0.1), 0.0);   // hdot >= -alpha(h) > 0 demands recovery
}

TEST(ClassK, LinearIsGammaH) {
  ClassK k{ClassKShape::kLinear, 5.0, 1.0};
  EXPECT_DOUBLE_EQ(k(0.1), 0.5);
  EXPECT_DOUBLE_EQ(k(-0.1), -0.5);
}

TEST(ClassK, CautionWeightGivesThePapersQuarterHSquared) {
  const ClassK k = ClassK{ClassKShape::kQuadratic, 1.0, 1.0}.with_weight(0.25);
  for (double h : {0.1, 1.0, 4.0}) {
    EXPECT_DOUBLE_EQ(k(h), h * h / 4);
    EXPECT_LT(k(h), ClassK{}(h));   // strictly smaller for h > 0
  }
}

TEST(ClassK, IsStrictlyIncreasing) {
  for (ClassK k : {ClassK{ClassKShape::kQuadratic, 1.5, 0.3}, ClassK{ClassKShape::kLinear, 3.0, 1.0}}) {
    double previous = k(-10.0);
    for (double h = -9.9; h < 10.0; h += 0.1) {
      EXPECT_GT(k(h), previous);
      previous = k(h);
    }
  }
}

TEST(ClassK, AFarBarrierGivesInfiniteAlphaSoItsRowCanNeverBind) {
  ClassK k;
  EXPECT_EQ(k(1e299), std::numeric_limits<double>::infinity());
  EXPECT_EQ(k(1e7), std::numeric_limits<double>::infinity());   // 1e14 > the 1e12 bound
  EXPECT_DOUBLE_EQ(k(1e5), 1e10);                                // below it: exact
}

TEST(ClassK, ADeeplyViolatedBarrierGivesAFiniteNegativeAlpha) {
  ClassK k;
  EXPECT_TRUE(std::isfinite(k(-1e299)));
  EXPECT_LT(k(-1e299), 0.0);
}

TEST(ClassK, RejectsNonPositiveGainAndWeightOutsideUnitInterval) {
  EXPECT_TRUE((ClassK{ClassKShape::kLinear, 1.0, 1.0}.valid()));
  EXPECT_FALSE((ClassK{ClassKShape::kLinear, 0.0, 1.0}.valid()));
  EXPECT_FALSE((ClassK{ClassKShape::kLinear, 1.0, 0.0}.valid()));
  EXPECT_FALSE((ClassK{ClassKShape::kLinear, 1.0, 1.5}.valid()));
  EXPECT_FALSE((ClassK{ClassKShape::kLinear, NAN, 1.0}.valid()));
}

TEST(ClassK, ShapeNamesRoundTrip) {
  for (ClassKShape s : {ClassKShape::kQuadratic, ClassKShape::kLinear}) EXPECT_EQ(parse_class_k_shape(to_string(s)), s);
  EXPECT_FALSE(parse_class_k_shape("cubic").has_value());
}

}  // namespace
}  // namespace semsafe::filter
