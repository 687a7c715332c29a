// Specification of the free-space evidence and of what it decides in the part split: space is seen
// empty where a camera that saw the object looked through it onto the object's surface; a split
// gives up only such space. The same L of two plates is a laptop (keyboard and screen, the corner
// between them in view: two parts) or a box seen from its top and front (the corner between them is
// the box's inside, behind both faces: one part that encloses it).
#include <gtest/gtest.h>

#include "perception/free_space.h"
#include "perception/metrics.h"
#include "perception/part_split.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

using testing::Points;

// A 1 m square wall in the plane x = 1 at 1 cm.
Points wall() {
  Points p;
  for (double y = -0.5; y <= 0.5; y += 0.01)
    for (double z = -0.5; z <= 0.5; z += 0.01) p.emplace_back(1.0, y, z);
  return p;
}

TEST(SeenThrough, SpaceBetweenTheCameraAndTheSurfaceIsSeenEmpty) {
  const SeenThrough seen(wall(), {Eigen::Vector3d::Zero()});
  EXPECT_TRUE(seen.seen_empty({0.5, 0.0, 0.0}));
  EXPECT_TRUE(seen.seen_empty({0.9, 0.2, -0.2}));
}

TEST(SeenThrough, SpaceBehindTheSurfaceOrOnItIsNot) {
  const SeenThrough seen(wall(), {Eigen::Vector3d::Zero()});
  EXPECT_FALSE(seen.seen_empty({1.2, 0.0, 0.0}));   // behind the wall
  EXPECT_FALSE(seen.seen_empty({1.0, 0.1, 0.1}));   // on it
}

TEST(SeenThrough, SpaceWhoseRayMissesTheSurfaceIsNotEvidence) {
  const SeenThrough seen(wall(), {Eigen::Vector3d::Zero()});
  EXPECT_FALSE(seen.seen_empty({0.5, 0.4, 0.0}));   // the ray leaves past the wall's edge
}

TEST(SeenThrough, WithoutCamerasNothingIsSeenEmpty) {
  const SeenThrough seen(wall(), {});
  EXPECT_FALSE(seen.has_cameras());
  EXPECT_FALSE(seen.seen_empty({0.5, 0.0, 0.0}));
}

// Two 32 x 22 x 20 cm plates meeting at a right angle along x: a horizontal one at z = z_plate and
// a vertical one at y = y_plate, 8 mm apart, with a little noise.
Points plates(double z_plate, double y_plate, std::uint64_t seed) {
  Points p;
  for (double x = 0.34; x <= 0.66; x += 0.008) {
    for (double y = -0.11; y <= 0.11; y += 0.008) p.emplace_back(x, y, z_plate);
    for (double z = 0.0; z <= 0.2; z += 0.008) p.emplace_back(x, y_plate, z);
  }
  std::mt19937_64 rng(seed);
  testing::add_noise(p, 0.001, rng);
  return p;
}

// Keyboard on the table and the screen at its rear edge: the corner above the keyboard and in front
// of the screen faces the cameras.
Points laptop() { return plates(0.0, 0.11, 1); }
// The top and the front face of a box whose other faces were not seen: the corner between them is
// the box's inside.
Points box_top_and_front() { return plates(0.2, -0.11, 2); }

// In front of the plates (toward -y) and above them, as a scan of the table sees them.
Viewpoints cameras_in_front() {
  Viewpoints v;
  for (double x : {-0.2, 0.2, 0.5, 0.8, 1.2}) v.emplace_back(x, -1.2, 1.0);
  return v;
}

TEST(SplitWithCameras, ByShapeAloneBothLsSplitInTwo) {
  EXPECT_EQ(split_into_parts(laptop()).size(), 2u);
  EXPECT_EQ(split_into_parts(box_top_and_front()).size(), 2u);
}

TEST(SplitWithCameras, ALaptopWhoseCornerWasSeenIntoSplitsInTwo) {
  EXPECT_EQ(split_into_parts(laptop(), {}, cameras_in_front()).size(), 2u);
}

TEST(SplitWithCameras, ABoxSeenFromTopAndFrontStaysWhole) {
  EXPECT_EQ(split_into_parts(box_top_and_front(), {}, cameras_in_front()).size(), 1u);
}

TEST(SplitWithCameras, TheEnvelopeOfABoxSeenFromTopAndFrontEnclosesItsInside) {
  const ObjectEnvelope env = fit_object_envelope(box_top_and_front(), 0.02, {}, {}, {}, cameras_in_front());
  for (const Eigen::Vector3d& inside : {Eigen::Vector3d(0.5, 0.0, 0.1), Eigen::Vector3d(0.4, 0.08, 0.02),
                                        Eigen::Vector3d(0.6, 0.1, 0.05)})
    EXPECT_TRUE(union_contains(env.parts, inside)) << inside.transpose();
}

TEST(SplitWithCameras, CamerasThatSawTheInsideOfTheBoxLetItSplit) {
  // Cameras behind and below the box saw through its inside onto the front and top faces.
  Viewpoints behind;
  for (double x : {0.2, 0.5, 0.8}) behind.emplace_back(x, 1.2, -0.8);
  EXPECT_EQ(split_into_parts(box_top_and_front(), {}, behind).size(), 2u);
}

}  // namespace
}  // namespace semsafe::perception
