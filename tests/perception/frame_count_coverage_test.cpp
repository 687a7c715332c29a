// More observations never shrink an envelope below the object: on every scene, scanned with 30, 60,
// 100 and 200 frames, every object that is not the support is covered 100% by its envelope. (The
// kitchen cabinet, a box seen from its front, top and sides, was split into four slabs once the
// shell of faces looked thin enough, at 100 and 200 frames: 67% coverage.)
//
// 320x240: the map lifts every pixel at that width as it lifts every other pixel at 640x480, so the
// fused clouds are about as dense; rendering is what the smaller images save. Each scene and frame
// count is one test case (a few to about twenty seconds each), so ctest -j spreads them.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "perception/scene_scan.h"
#include "perception/scene_truth.h"
#include "render/dataset.h"
#include "sim/scene.h"

namespace semsafe::perception {
namespace {

using Scan = std::tuple<std::string, int>;   // scene, frames

class CoverageOverFrameCounts : public ::testing::TestWithParam<Scan> {};

TEST_P(CoverageOverFrameCounts, EveryObjectBesideTheSupportIsCoveredCompletely) {
  const auto& [name, frames] = GetParam();
  const sim::SceneDescription scene = sim::load_scene(name, 0);
  const render::RenderSettings settings = render::scan_settings(320, 240, frames, 0, false, 0.0, 0.0);
  const MapResult map = map_scene_scan(scene, settings);
  const MapMetrics metrics = evaluate_map(map, truth_from_scene(scene));
  for (const auto& m : metrics.objects) {
    if (m.is_support) continue;
    ASSERT_TRUE(m.found) << name << " at " << frames << " frames: " << m.name << " not in the map";
    EXPECT_DOUBLE_EQ(m.coverage, 1.0) << name << " at " << frames << " frames: " << m.name << " ("
                                      << m.envelope_parts << " envelope parts, tightness " << m.tightness << ")";
  }
}

// The coverage samples leave out what lies on or inside another object, and only that: the kitchen's
// cutting board lies across the stove's corner, the paper towel roll stands on the counter.
TEST(CoverageTruth, SurfaceOnOrInsideAnotherObjectIsLeftOutAndCounted) {
  const sim::SceneDescription scene = sim::load_scene("kitchen", 0);
  const std::vector<TruthObject> truth = truth_from_scene(scene);
  const sim::SceneObject* board = scene.find("cutting_board");
  ASSERT_NE(board, nullptr);
  for (const TruthObject& t : truth) {
    if (t.name == "stove") {
      EXPECT_GT(t.buried_surface_samples, 0u);
      for (const auto& x : t.surface) ASSERT_GT(board->distance(x), 0.0) << x.transpose();
    } else if (t.name == "paper_towel" || t.name == "cabinet") {
      EXPECT_EQ(t.buried_surface_samples, 0u) << t.name;
      EXPECT_EQ(t.surface.size(), scene.find(t.name)->sample_surface(0.005).size()) << t.name;
    }
  }
}

std::string scan_name(const ::testing::TestParamInfo<Scan>& info) {
  return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param)) + "_frames";
}

INSTANTIATE_TEST_SUITE_P(Scenes, CoverageOverFrameCounts,
                         ::testing::Combine(::testing::Values("books", "laptop_books", "balloons_towel", "kitchen"),
                                            ::testing::Values(30, 60, 100, 200)),
                         scan_name);

}  // namespace
}  // namespace semsafe::perception
