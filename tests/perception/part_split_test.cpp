// Specification of the part splitting: an L-shaped (laptop-like) cloud becomes two parts, convex
// shapes stay whole, and the union envelope still encloses every point.
#include <gtest/gtest.h>

#include <array>
#include <random>
#include <set>

#include "perception/part_split.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

using testing::Points;

struct Laptop {
  Points base, screen;
  Points all() const {
    Points p = base;
    p.insert(p.end(), screen.begin(), screen.end());
    return p;
  }
};

// Keyboard slab on the table and a screen tilted 15 degrees back from vertical at its rear edge.
Laptop make_laptop(std::mt19937_64& rng) {
  Laptop l;
  l.base = testing::sample_box({0.16, 0.11, 0.009}, testing::make_pose({0.5, 0.0, 0.009}), 0.008, false);
  const double tilt = 15.0 * M_PI / 180.0;
  const Eigen::Vector3d hinge(0.5, 0.11, 0.018);
  auto pose = testing::make_pose(hinge + Eigen::Vector3d(0.0, 0.10 * std::sin(tilt), 0.10 * std::cos(tilt)),
                                 Eigen::Vector3d::UnitX(), -tilt);
  l.screen = testing::sample_box({0.16, 0.005, 0.10}, pose, 0.008);
  testing::add_noise(l.base, 0.0015, rng);
  testing::add_noise(l.screen, 0.0015, rng);
  return l;
}

struct Balloon {
  Points body, string;
  Points all() const {
    Points p = body;
    p.insert(p.end(), string.begin(), string.end());
    return p;
  }
};

// An ellipsoid body with a string hanging below it, observed as a noisy dotted line with a gap
// (thin structures come and go in depth images).
Balloon make_balloon(std::mt19937_64& rng) {
  Balloon b;
  b.body = testing::sample_ellipsoid({0.11, 0.11, 0.135}, testing::make_pose({0.5, 0.2, 0.72}), 2500, rng);
  for (double z = 0.10; z < 0.58; z += 0.01)
    if (z < 0.2 || z > 0.32) b.string.emplace_back(0.5, 0.2, z);
  testing::add_noise(b.body, 0.002, rng);
  testing::add_noise(b.string, 0.004, rng);
  return b;
}

TEST(PartSplit, LaptopLikeLShapeSplitsIntoKeyboardAndScreen) {
  std::mt19937_64 rng(11);
  const Laptop laptop = make_laptop(rng);
  const auto parts = split_into_parts(laptop.all());
  ASSERT_EQ(parts.size(), 2u);
  // Away from the hinge (where the slabs touch and either part is right), each part's points come
  // from one slab.
  std::set<std::array<double, 3>> base;
  for (const auto& p : laptop.base) base.insert({p.x(), p.y(), p.z()});
  const Eigen::Vector2d hinge_yz(0.11, 0.018);
  for (const auto& part : parts) {
    size_t from_base = 0, counted = 0;
    for (const auto& p : part) {
      if ((Eigen::Vector2d(p.y(), p.z()) - hinge_yz).norm() < 0.05) continue;   // the slab's reach
      ++counted;
      from_base += base.count({p.x(), p.y(), p.z()});
    }
    const double share = static_cast<double>(from_base) / counted;
    EXPECT_TRUE(share > 0.95 || share < 0.05) << "mixed part, base share " << share;
  }
}

TEST(PartSplit, LaptopUnionIsMuchTighterThanOneSuperquadricAndEnclosesEveryPoint) {
  std::mt19937_64 rng(12);
  const Points pts = make_laptop(rng).all();
  const ObjectEnvelope env = fit_object_envelope(pts, 0.0);
  ASSERT_EQ(env.parts.size(), 2u);
  const double union_volume = env.parts[0].volume() + env.parts[1].volume();
  const double single_volume = fit_superquadric(pts, 0.0).enclosing.volume();
  EXPECT_LT(union_volume, 0.5 * single_volume);
  for (const auto& p : pts) {
    const bool inside = env.parts[0].inside_outside(p) <= 1.0 || env.parts[1].inside_outside(p) <= 1.0;
    ASSERT_TRUE(inside);
  }
}

TEST(PartSplit, ConvexShapesStayInOnePart) {
  std::mt19937_64 rng(13);
  Points box = testing::sample_box({0.12, 0.08, 0.03}, testing::make_pose({0, 0, 0.03}), 0.008, false);
  Points cylinder = testing::sample_cylinder(0.05, 0.13, testing::make_pose({0, 0, 0.13}), 0.008);
  Points ball = testing::sample_ellipsoid({0.12, 0.12, 0.12}, testing::make_pose({0, 0, 0.2}), 1500, rng);
  for (Points* p : {&box, &cylinder, &ball}) testing::add_noise(*p, 0.0015, rng);
  EXPECT_EQ(split_into_parts(box).size(), 1u);
  EXPECT_EQ(split_into_parts(cylinder).size(), 1u);
  EXPECT_EQ(split_into_parts(ball).size(), 1u);
}

TEST(PartSplit, EveryPointLandsInExactlyOnePart) {
  std::mt19937_64 rng(14);
  for (const Points& pts : {make_laptop(rng).all(), make_balloon(rng).all()}) {
    size_t total = 0;
    for (const auto& part : split_into_parts(pts)) total += part.size();
    EXPECT_EQ(total, pts.size());
  }
}

TEST(PartSplit, HangingStringBecomesASlenderPartOfItsOwn) {
  std::mt19937_64 rng(16);
  const Balloon balloon = make_balloon(rng);
  const auto parts = split_into_parts(balloon.all());
  ASSERT_EQ(parts.size(), 2u);
  // The string part holds the string's points (and none of the body's): all near the vertical line.
  const auto& string_part = parts[0].size() < parts[1].size() ? parts[0] : parts[1];
  EXPECT_EQ(string_part.size(), balloon.string.size());
  for (const auto& p : string_part) EXPECT_LT(Eigen::Vector2d(p.x() - 0.5, p.y() - 0.2).norm(), 0.03);
}

TEST(PartSplit, UniformlyThinStickHasNoTail) {
  std::mt19937_64 rng(17);
  Points stick = testing::sample_cylinder(0.008, 0.2, testing::make_pose({0, 0, 0.2}), 0.005);
  testing::add_noise(stick, 0.0015, rng);
  const TailSplit split = find_slender_tails(stick);
  EXPECT_TRUE(split.tails.empty());
  EXPECT_EQ(split.body.size(), stick.size());
}

TEST(PartSplit, StringEnvelopeIsSlenderAndReachesBeyondTheLastObservedPoint) {
  std::mt19937_64 rng(18);
  const Balloon balloon = make_balloon(rng);
  const ObjectEnvelope env = fit_object_envelope(balloon.all(), 0.0);
  ASSERT_EQ(env.parts.size(), 2u);
  const auto& body = env.parts[0].volume() > env.parts[1].volume() ? env.parts[0] : env.parts[1];
  const auto& string = env.parts[0].volume() > env.parts[1].volume() ? env.parts[1] : env.parts[0];
  // Slender: a small fraction of the body's volume, though almost three times as long.
  EXPECT_LT(string.volume(), 0.1 * body.volume());
  // The free end is extended (slender_end_extension_m = 0.1): 5 cm below the lowest string point
  // (z = 0.1) is still inside; 20 cm below is not.
  EXPECT_LE(string.inside_outside({0.5, 0.2, 0.05}), 1.0);
  EXPECT_GT(string.inside_outside({0.5, 0.2, -0.1}), 1.0);
  for (const auto& p : balloon.all()) ASSERT_TRUE(body.inside_outside(p) <= 1.0 || string.inside_outside(p) <= 1.0);
}

TEST(PartSplit, HangingStringReachesDownToTheFloorBeneathIt) {
  std::mt19937_64 rng(18);
  const Points pts = make_balloon(rng).all();
  const FloorBelow floor = [](const Eigen::Vector3d&) { return std::optional<double>(-0.25); };
  const Eigen::Vector3d above_floor(0.5, 0.2, -0.2);   // 30 cm below the lowest string point
  auto inside = [&](const ObjectEnvelope& env) {
    for (const auto& part : env.parts)
      if (part.inside_outside(above_floor) <= 1.0) return true;
    return false;
  };
  EXPECT_TRUE(inside(fit_object_envelope(pts, 0.0, {}, {}, floor)));
  EXPECT_FALSE(inside(fit_object_envelope(pts, 0.0)));
}

TEST(PartSplit, StringSplitMakesTheBalloonEnvelopeMuchTighter) {
  std::mt19937_64 rng(19);
  const Points pts = make_balloon(rng).all();
  PartSplitOptions no_tails;
  no_tails.split_slender_tails = false;
  const ObjectEnvelope with = fit_object_envelope(pts, 0.02);
  const ObjectEnvelope without = fit_object_envelope(pts, 0.02, no_tails);
  double with_volume = 0.0;
  for (const auto& part : with.parts) with_volume += part.volume();
  double without_volume = 0.0;
  for (const auto& part : without.parts) without_volume += part.volume();
  EXPECT_LT(with_volume, 0.7 * without_volume);
}

TEST(PartSplit, RansacPlaneFindsTheDominantPlane) {
  std::mt19937_64 rng(15);
  Points pts = testing::sample_box({0.3, 0.2, 0.001}, testing::make_pose({0, 0, 0.4}), 0.01);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 200; ++i) pts.emplace_back(u(rng), u(rng), u(rng));   // 200 clutter points
  bool found = false;
  const Plane plane = fit_plane_ransac(pts, 0.005, 200, 1, found);
  ASSERT_TRUE(found);
  EXPECT_GT(std::abs(plane.normal.z()), 0.999);
  EXPECT_NEAR(std::abs(plane.offset), 0.4, 0.003);
}

}  // namespace
}  // namespace semsafe::perception
