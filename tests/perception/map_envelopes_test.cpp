// Specification of the map's envelope stage: every object gets an envelope that encloses its points
// with the margin; objects too small to fit get the envelope stage's bounding superquadric and a
// warning naming them, never a silent gap in the safety envelopes.
#include <gtest/gtest.h>

#include <random>

#include "perception/map_envelopes.h"
#include "perception/metrics.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

MapObject object_with(int id, const std::string& label, const testing::Points& pts) {
  MapObject o;
  o.id = id;
  o.label = label;
  for (const auto& p : pts) o.cloud.push_back(p.cast<float>());
  return o;
}

// The 14 points at distance margin_m around p along the axes and the cube diagonals.
testing::Points margin_probes(const Eigen::Vector3d& p, double margin_m) {
  testing::Points out;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z) {
        const int nonzero = (x != 0) + (y != 0) + (z != 0);
        if (nonzero == 1 || nonzero == 3) out.push_back(p + margin_m * Eigen::Vector3d(x, y, z).normalized());
      }
  return out;
}

bool warned_about(const MapResult& map, int id) {
  for (const auto& w : map.warnings)
    if (w.find("object " + std::to_string(id) + " ") != std::string::npos) return true;
  return false;
}

TEST(MapEnvelopes, ObjectsWithFewerThanFourPointsGetTheBoundingEnvelopeAndAWarning) {
  MapResult map;
  map.objects.push_back(object_with(7, "pen", {{0.5, 0.1, 0.2}, {0.52, 0.1, 0.2}, {0.5, 0.13, 0.21}}));
  map.objects.push_back(object_with(8, "crumb", {{0.1, -0.2, 0.05}}));
  fit_map_envelopes(map);
  for (const MapObject& o : map.objects) {
    EXPECT_TRUE(o.envelope_stats.bounding_box_fallback) << o.label;
    ASSERT_EQ(o.envelope.size(), 1u) << o.label;
    EXPECT_TRUE(warned_about(map, o.id)) << o.label;
    for (const auto& p : o.cloud)
      for (const auto& q : margin_probes(p.cast<double>(), 0.02)) EXPECT_LE(o.envelope[0].inside_outside(q), 1.0) << o.label;
  }
}

TEST(MapEnvelopes, FittedObjectEnclosesEveryPointWithoutFallbackOrWarning) {
  MapResult map;
  std::mt19937_64 rng(3);
  testing::Points box = testing::sample_box({0.1, 0.06, 0.04}, testing::make_pose({0.4, 0.0, 0.04}), 0.01);
  testing::add_noise(box, 0.002, rng);
  map.objects.push_back(object_with(3, "box", box));
  fit_map_envelopes(map);
  const MapObject& o = map.objects[0];
  EXPECT_FALSE(o.envelope_stats.bounding_box_fallback);
  EXPECT_FALSE(warned_about(map, o.id));
  ASSERT_FALSE(o.envelope.empty());
  for (const auto& p : o.cloud) EXPECT_TRUE(union_contains(o.envelope, p.cast<double>()));
}

TEST(MapEnvelopes, ObjectWithoutPointsIsAnErrorNamingIt) {
  MapResult map;
  map.objects.push_back(object_with(5, "ghost", {}));
  try {
    fit_map_envelopes(map);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("object 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semsafe::perception
