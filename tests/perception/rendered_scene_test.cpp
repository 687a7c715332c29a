// End to end on the renderer's output: a tabletop scene scanned with depth and pose noise is mapped
// with every object found, correctly labelled, and enclosed by its envelope (coverage 100% with the
// margin) — the property the safety filter relies on.
#include <gtest/gtest.h>

#include <algorithm>

#include "dataset_files.h"
#include "perception/pipeline.h"
#include "perception/scene_truth.h"
#include "render/dataset.h"
#include "sim/scene.h"

namespace semsafe::perception {
namespace {

struct RenderedMap {
  sim::SceneDescription scene;
  MapResult map;
  MapMetrics metrics;
};

// 12 noisy frames at 320x240, rendered once per scene for all tests of this file.
const RenderedMap& rendered(const std::string& name) {
  static std::map<std::string, RenderedMap> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  RenderedMap r;
  r.scene = sim::load_scene(name, 1);
  render::RenderSettings s;
  s.width = 320;
  s.height = 240;
  s.frames = 12;
  s.depth_noise = true;
  s.pose_noise_m = 0.003;
  s.pose_noise_deg = 0.2;
  s.seed = 1;
  const testing::TempDir dir("rendered_" + name);
  render::render_dataset(r.scene, s, (dir.path / "ds").string());
  const RgbdDataset ds = RgbdDataset::open((dir.path / "ds").string());
  r.map = map_dataset(ds);
  r.metrics = evaluate_map(r.map, truth_from_scene(r.scene));
  return cache.emplace(name, std::move(r)).first->second;
}

class RenderedTabletop : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderedTabletop, FindsEveryObjectWithTheCorrectLabel) {
  const RenderedMap& r = rendered(GetParam());
  EXPECT_TRUE(r.metrics.missed.empty());
  EXPECT_TRUE(r.metrics.spurious.empty());
  for (const auto& m : r.metrics.objects) {
    EXPECT_TRUE(m.found) << m.name;
    EXPECT_TRUE(m.label_correct) << m.name << " labelled " << m.map_label;
  }
}

TEST_P(RenderedTabletop, EveryObjectIsSupportedByMostFrames) {
  const RenderedMap& r = rendered(GetParam());
  for (const auto& m : r.metrics.objects) EXPECT_GE(m.supporting_frames, 6) << m.name;
  EXPECT_TRUE(r.map.dropped.empty());
}

TEST_P(RenderedTabletop, EnvelopesCoverEveryObjectOnTheTable) {
  const RenderedMap& r = rendered(GetParam());
  for (const auto& m : r.metrics.objects) {
    if (m.is_support) continue;   // the table's legs are partly out of view
    EXPECT_DOUBLE_EQ(m.coverage, 1.0) << m.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, RenderedTabletop, ::testing::Values("books", "laptop_books", "balloons_towel"));

const ObjectMetrics& metrics_of(const MapMetrics& m, const std::string& name) {
  for (const auto& o : m.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no metrics for " + name);
}

TEST(RenderedBalloons, EachBalloonStringGetsASlenderPartOfItsOwn) {
  const RenderedMap& r = rendered("balloons_towel");
  int balloons = 0;
  for (const auto& o : r.map.objects) {
    if (o.label != "balloon") continue;
    ++balloons;
    ASSERT_GE(o.envelope.size(), 2u);
    // Slender: the middle half-extent is under a third of the longest, margin included.
    int slender = 0;
    for (const auto& part : o.envelope) {
      Eigen::Vector3d h = part.scale;
      std::sort(h.data(), h.data() + 3);
      slender += h(1) < h(2) / 3.0 ? 1 : 0;
    }
    EXPECT_EQ(slender, 1) << "balloon " << o.id;
  }
  EXPECT_EQ(balloons, 2);
}

TEST(RenderedBalloons, StringPartsMakeTheBalloonEnvelopesTighterAndKeepFullCoverage) {
  const RenderedMap& r = rendered("balloons_towel");
  MapResult without = r.map;
  EnvelopeOptions no_tails;
  no_tails.split.split_slender_tails = false;
  fit_map_envelopes(without, no_tails);
  const MapMetrics m_without = evaluate_map(without, truth_from_scene(r.scene));
  for (const std::string name : {"balloon_1", "balloon_2"}) {
    const ObjectMetrics& with = metrics_of(r.metrics, name);
    EXPECT_DOUBLE_EQ(with.coverage, 1.0) << name;
    EXPECT_LT(with.tightness, 0.8 * metrics_of(m_without, name).tightness) << name;
  }
}

}  // namespace
}  // namespace semsafe::perception
