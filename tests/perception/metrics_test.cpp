// Specification of the map metrics: matching map objects to true objects, coverage and tightness of
// the envelopes, missed and spurious objects.
#include <gtest/gtest.h>

#include "perception/map_envelopes.h"
#include "perception/metrics.h"
#include "synthetic.h"

namespace semsafe::perception {
namespace {

TruthObject box_truth(const std::string& name, const std::string& label, const Eigen::Vector3d& half,
                      const Eigen::Vector3d& center) {
  TruthObject t;
  t.name = name;
  t.label = label;
  t.contains = [=](const Eigen::Vector3d& x) { return ((x - center).cwiseAbs() - half).maxCoeff() <= 0; };
  t.distance = [=](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = (x - center).cwiseAbs() - half;
    return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
  };
  t.volume_m3 = 8 * half.prod();
  t.centroid = center;
  t.surface = testing::sample_box(half, testing::make_pose(center), 0.005);
  return t;
}

MapObject object_from(const std::vector<Eigen::Vector3d>& pts, int id, const std::string& label) {
  MapObject o;
  o.id = id;
  o.label = label;
  o.confidence = 1.0;
  o.supporting_frames = 5;
  for (const auto& p : pts) o.cloud.push_back(p.cast<float>());
  return o;
}

TEST(Metrics, PerfectObservationIsFoundLabelledCoveredAndTight) {
  const Eigen::Vector3d half(0.1, 0.07, 0.03), c(0.5, 0.1, 0.03);
  const auto truth = std::vector<TruthObject>{box_truth("book", "books", half, c)};
  MapResult map;
  map.objects.push_back(object_from(testing::sample_box(half, testing::make_pose(c), 0.01), 0, "books"));
  EnvelopeOptions eo;
  eo.margin_m = 0.01;
  fit_map_envelopes(map, eo);
  const MapMetrics m = evaluate_map(map, truth);
  ASSERT_EQ(m.objects.size(), 1u);
  const ObjectMetrics& o = m.objects[0];
  EXPECT_TRUE(o.found);
  EXPECT_TRUE(o.label_correct);
  EXPECT_DOUBLE_EQ(o.coverage, 1.0);
  EXPECT_LT(o.centroid_error_m, 0.003);
  // The margin alone makes the envelope (0.11 * 0.08 * 0.04) / (0.1 * 0.07 * 0.03) = 1.68 times larger.
  EXPECT_GT(o.tightness, 1.6);
  EXPECT_LT(o.tightness, 2.2);
  EXPECT_TRUE(m.missed.empty());
  EXPECT_TRUE(m.spurious.empty());
}

TEST(Metrics, WrongLabelIsReportedAndACutOffEnvelopeLosesCoverage) {
  const Eigen::Vector3d half(0.1, 0.07, 0.03), c(0.5, 0.1, 0.03);
  const auto truth = std::vector<TruthObject>{box_truth("book", "books", half, c)};
  MapResult map;
  // Only the top half of the box was observed, and it was called a laptop.
  auto pts = testing::sample_box(Eigen::Vector3d(0.1, 0.07, 0.015), testing::make_pose(c + Eigen::Vector3d(0, 0, 0.015)), 0.01);
  map.objects.push_back(object_from(pts, 0, "laptop"));
  EnvelopeOptions eo;
  eo.margin_m = 0.0;
  fit_map_envelopes(map, eo);
  const ObjectMetrics o = evaluate_map(map, truth).objects[0];
  EXPECT_TRUE(o.found);
  EXPECT_FALSE(o.label_correct);
  EXPECT_LT(o.coverage, 0.9);
  EXPECT_GT(o.coverage, 0.4);
}

TEST(Metrics, UnmatchedTruthIsMissedAndUnmatchedMapObjectIsSpurious) {
  const auto truth = std::vector<TruthObject>{box_truth("book", "books", {0.1, 0.07, 0.03}, {0.5, 0.1, 0.03}),
                                              box_truth("cup", "cup", {0.04, 0.04, 0.05}, {0.2, -0.3, 0.05})};
  MapResult map;
  map.objects.push_back(object_from(testing::sample_box({0.1, 0.07, 0.03}, testing::make_pose({0.5, 0.1, 0.03}), 0.01), 3, "books"));
  map.objects.push_back(object_from(testing::sample_box({0.05, 0.05, 0.05}, testing::make_pose({-0.5, 0.5, 0.05}), 0.01), 4, "plant"));
  fit_map_envelopes(map);
  const MapMetrics m = evaluate_map(map, truth);
  ASSERT_EQ(m.missed.size(), 1u);
  EXPECT_EQ(m.missed[0], "cup");
  ASSERT_EQ(m.spurious.size(), 1u);
  EXPECT_EQ(m.spurious[0].map_id, 4);
  EXPECT_EQ(m.spurious[0].label, "plant");
  const auto j = metrics_to_json(m);
  EXPECT_EQ(j["summary"]["found"], 1);
  EXPECT_EQ(j["summary"]["missed"], 1);
  EXPECT_EQ(j["summary"]["min_coverage_non_support"], 0.0);   // a missed object covers nothing
}

TEST(Metrics, UnionVolumeOfDisjointPartsIsTheSumAndOfNestedPartsTheLarger) {
  geometry::Superquadric a, b;
  a.scale = b.scale = {0.1, 0.1, 0.1};
  b.center = {1.0, 0, 0};
  const double sum = a.volume() + b.volume();
  EXPECT_NEAR(union_volume({a, b}, 40000, 1), sum, 0.04 * sum);
  geometry::Superquadric inner = a;
  inner.scale *= 0.5;
  EXPECT_NEAR(union_volume({a, inner}, 40000, 2), a.volume(), 0.04 * a.volume());
}

}  // namespace
}  // namespace semsafe::perception
