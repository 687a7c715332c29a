// Specification of the map files: map.json + PCD clouds round-trip exactly, PCL reads the clouds,
// and damaged map folders are one-line errors.
#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "dataset_files.h"
#include "perception/map_envelopes.h"
#include "perception/map_io.h"
#include "perception/object_map.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

namespace fs = std::filesystem;

MapResult small_map() {
  const auto scene = testing::tabletop_scene();
  const auto k = testing::make_intrinsics(160, 120);
  testing::OrbitOptions o;
  o.frames = 4;
  const auto frames = testing::orbit_frames(scene, k, o);
  MapBuilder b;
  const InstanceSegmenter seg;
  const GroundTruthLabeller lab(scene.objects);
  for (const auto& f : frames) b.add_frame(f, k, seg, lab);
  b.add_warning("a warning that must survive the round trip");
  MapResult map = b.finish();
  fit_map_envelopes(map);
  return map;
}

TEST(MapIo, RoundTripPreservesObjectsCloudsEnvelopesAndWarnings) {
  const testing::TempDir dir("map_round_trip");
  const MapResult map = small_map();
  save_map(map, dir.str(), {{"dataset", "synthetic"}});
  const MapResult back = load_map(dir.str());
  ASSERT_EQ(back.objects.size(), map.objects.size());
  EXPECT_EQ(back.warnings, map.warnings);
  EXPECT_EQ(back.frames, map.frames);
  for (size_t i = 0; i < map.objects.size(); ++i) {
    const MapObject &a = map.objects[i], &b = back.objects[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.label_votes, b.label_votes);
    EXPECT_EQ(a.supporting_frames, b.supporting_frames);
    EXPECT_EQ(a.viewpoints.size(), static_cast<size_t>(a.supporting_frames));   // one camera per frame
    EXPECT_EQ(a.viewpoints, b.viewpoints);
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    for (size_t p = 0; p < a.cloud.size(); ++p) ASSERT_EQ(a.cloud[p], b.cloud[p]);   // bit-exact floats
    ASSERT_EQ(a.envelope.size(), b.envelope.size());
    for (size_t e = 0; e < a.envelope.size(); ++e) {
      EXPECT_EQ(a.envelope[e].center, b.envelope[e].center);
      EXPECT_EQ(a.envelope[e].rotation, b.envelope[e].rotation);
      EXPECT_EQ(a.envelope[e].scale, b.envelope[e].scale);
      EXPECT_EQ(a.envelope[e].eps1, b.envelope[e].eps1);
    }
    EXPECT_EQ(a.envelope_stats.parts, b.envelope_stats.parts);
    EXPECT_DOUBLE_EQ(a.envelope_stats.max_growth_factor, b.envelope_stats.max_growth_factor);
  }
}

TEST(MapIo, CloudFilesAreStandardPcdThatPclReads) {
  const testing::TempDir dir("map_pcd");
  const MapResult map = small_map();
  save_map(map, dir.str());
  pcl::PointCloud<pcl::PointXYZ> pc;
  ASSERT_EQ(pcl::io::loadPCDFile((dir.path / "clouds" / "object_000.pcd").string(), pc), 0);
  ASSERT_EQ(pc.size(), map.objects[0].cloud.size());
  EXPECT_EQ(pc[5].x, map.objects[0].cloud[5].x());
  EXPECT_EQ(pc[5].z, map.objects[0].cloud[5].z());
}

TEST(MapIo, DamagedMapFolderIsAOneLineError) {
  const testing::TempDir dir("map_damaged");
  save_map(small_map(), dir.str());
  fs::remove(dir.path / "clouds" / "object_001.pcd");
  try {
    load_map(dir.str());
    FAIL() << "expected MapIoError";
  } catch (const MapIoError& e) {
    EXPECT_NE(std::string(e.what()).find("object_001.pcd"), std::string::npos) << e.what();
  }
  testing::write_text(dir.path / "map.json", "{\"format\":\"semsafe-map-1\", \"objects\": [");
  EXPECT_THROW(load_map(dir.str()), MapIoError);
  EXPECT_THROW(load_map((dir.path / "absent").string()), MapIoError);
}

TEST(MapIo, PointCountMismatchBetweenJsonAndPcdIsAnError) {
  const testing::TempDir dir("map_mismatch");
  const MapResult map = small_map();
  save_map(map, dir.str());
  Cloud fewer = map.objects[0].cloud;
  fewer.pop_back();
  write_pcd((dir.path / "clouds" / "object_000.pcd").string(), fewer);
  EXPECT_THROW(load_map(dir.str()), MapIoError);
}

TEST(MapIo, NonFinitePointsAreRefusedOnWrite) {
  const testing::TempDir dir("map_nan");
  Cloud bad = {{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}};
  EXPECT_THROW(write_pcd((dir.path / "bad.pcd").string(), bad), MapIoError);
  EXPECT_FALSE(fs::exists(dir.path / "bad.pcd"));
}

}  // namespace
}  // namespace semsafe::perception
