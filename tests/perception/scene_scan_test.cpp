// The in-memory scan is the file path without files: mapping a scene's scan in memory gives the
// same map, object for object and point for point, as rendering it to a folder and mapping that.
#include <gtest/gtest.h>

#include "dataset_files.h"
#include "perception/scene_scan.h"
#include "render/osmesa_context.h"
#include "sim/scene.h"

namespace semsafe::perception {
namespace {

render::RenderSettings small_noisy_scan() {
  // Depth and pose noise on: the quantisation of both must match the files'.
  return render::scan_settings(320, 240, 6, 7, true, 0.003, 0.2);
}

struct BothMaps {
  MapResult from_files, in_memory;
};

const BothMaps& both_maps() {
  static const BothMaps maps = [] {
    const sim::SceneDescription scene = sim::load_scene("laptop_books", 1);
    const render::RenderSettings s = small_noisy_scan();
    BothMaps m;
    const testing::TempDir dir("scene_scan");
    render::render_dataset(scene, s, (dir.path / "ds").string());
    const RgbdDataset ds = RgbdDataset::open((dir.path / "ds").string());
    const DatasetInputs in = default_inputs(ds);
    m.from_files = map_dataset(ds, *in.segmenter, *in.labeller);
    m.in_memory = map_scene_scan(scene, s);
    return m;
  }();
  return maps;
}

TEST(SceneScan, FindsTheSameObjectsWithTheSameLabelsAndCounts) {
  const BothMaps& m = both_maps();
  ASSERT_FALSE(m.from_files.objects.empty());
  EXPECT_EQ(m.in_memory.frames, m.from_files.frames);
  EXPECT_EQ(m.in_memory.voxel_m, m.from_files.voxel_m);
  ASSERT_EQ(m.in_memory.objects.size(), m.from_files.objects.size());
  for (size_t i = 0; i < m.from_files.objects.size(); ++i) {
    const MapObject& a = m.from_files.objects[i];
    const MapObject& b = m.in_memory.objects[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.label, a.label);
    EXPECT_EQ(b.confidence, a.confidence) << a.label;
    EXPECT_EQ(b.label_votes, a.label_votes) << a.label;
    EXPECT_EQ(b.supporting_frames, a.supporting_frames) << a.label;
    EXPECT_EQ(b.detections, a.detections) << a.label;
  }
  EXPECT_EQ(m.in_memory.warnings, m.from_files.warnings);
  EXPECT_EQ(m.in_memory.dropped.size(), m.from_files.dropped.size());
}

TEST(SceneScan, FusesTheSameCloudsPointForPoint) {
  const BothMaps& m = both_maps();
  ASSERT_EQ(m.in_memory.objects.size(), m.from_files.objects.size());
  for (size_t i = 0; i < m.from_files.objects.size(); ++i) {
    const Cloud& a = m.from_files.objects[i].cloud;
    const Cloud& b = m.in_memory.objects[i].cloud;
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(b.size(), a.size()) << m.from_files.objects[i].label;
    size_t different = 0;
    for (size_t j = 0; j < a.size(); ++j) different += a[j] == b[j] ? 0 : 1;
    EXPECT_EQ(different, 0u) << m.from_files.objects[i].label;
  }
}

TEST(SceneScan, FitsTheSameEnvelopes) {
  const BothMaps& m = both_maps();
  ASSERT_EQ(m.in_memory.objects.size(), m.from_files.objects.size());
  for (size_t i = 0; i < m.from_files.objects.size(); ++i) {
    const auto& a = m.from_files.objects[i].envelope;
    const auto& b = m.in_memory.objects[i].envelope;
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(b.size(), a.size());
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(b[k].center, a[k].center);
      EXPECT_EQ(b[k].scale, a[k].scale);
      EXPECT_EQ(b[k].rotation, a[k].rotation);
      EXPECT_EQ(b[k].eps1, a[k].eps1);
      EXPECT_EQ(b[k].eps2, a[k].eps2);
    }
  }
}

TEST(SceneScan, RefusesAScanWithoutFrames) {
  render::RenderSettings s = small_noisy_scan();
  s.frames = 0;
  EXPECT_THROW(map_scene_scan(sim::load_scene("laptop_books", 1), s), render::RenderError);
}

}  // namespace
}  // namespace semsafe::perception
