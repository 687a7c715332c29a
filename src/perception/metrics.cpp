#include "perception/metrics.h"

#include <algorithm>
#include <random>
#include <tuple>

namespace semsafe::perception {

bool union_contains(const geometry::SuperquadricUnion& u, const Eigen::Vector3d& x) {
  for (const auto& sq : u)
    if (sq.inside_outside(x) <= 1.0) return true;
  return false;
}

double union_volume(const geometry::SuperquadricUnion& u, int samples, std::uint64_t seed) {
  if (u.empty()) return 0.0;
  if (u.size() == 1) return u[0].volume();
  // Monte Carlo over the union's world bounding box (each member's box: |R| a around the centre).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& sq : u) {
    const Eigen::Vector3d r = sq.rotation.cwiseAbs() * sq.scale;
    lo = lo.cwiseMin(sq.center - r);
    hi = hi.cwiseMax(sq.center + r);
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d x = lo + (hi - lo).cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    inside += union_contains(u, x) ? 1 : 0;
  }
  return (hi - lo).prod() * inside / std::max(1, samples);
}

Eigen::Vector3d union_centroid(const geometry::SuperquadricUnion& u) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (const auto& sq : u) {
    sum += sq.volume() * sq.center;
    total += sq.volume();
  }
  return total > 0 ? Eigen::Vector3d(sum / total) : sum;
}

MapMetrics evaluate_map(const MapResult& map, const std::vector<TruthObject>& truth, const MetricsOptions& options) {
  // Share of each map object's points within match distance of each true object.
  std::vector<std::tuple<double, size_t, size_t>> pairs;   // (fraction, truth index, map index)
  for (size_t m = 0; m < map.objects.size(); ++m) {
    const Cloud& cloud = map.objects[m].cloud;
    if (cloud.empty()) continue;
    for (size_t t = 0; t < truth.size(); ++t) {
      size_t near = 0;
      for (const auto& p : cloud) near += truth[t].distance(p.cast<double>()) <= options.match_distance_m ? 1 : 0;
      const double fraction = static_cast<double>(near) / static_cast<double>(cloud.size());
      if (fraction >= options.min_match_fraction) pairs.emplace_back(fraction, t, m);
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  std::vector<int> map_of_truth(truth.size(), -1), truth_of_map(map.objects.size(), -1);
  std::vector<double> fraction_of_truth(truth.size(), 0.0);
  for (const auto& [fraction, t, m] : pairs) {
    if (map_of_truth[t] >= 0 || truth_of_map[m] >= 0) continue;
    map_of_truth[t] = static_cast<int>(m);
    truth_of_map[m] = static_cast<int>(t);
    fraction_of_truth[t] = fraction;
  }

  MapMetrics out;
  for (size_t t = 0; t < truth.size(); ++t) {
    const TruthObject& truth_obj = truth[t];
    ObjectMetrics om;
    om.name = truth_obj.name;
    om.label = truth_obj.label;
    om.is_support = truth_obj.is_support;
    om.buried_surface_samples = truth_obj.buried_surface_samples;
    if (map_of_truth[t] < 0) {
      out.missed.push_back(truth_obj.name);
      out.objects.push_back(om);
      continue;
    }
    const MapObject& mo = map.objects[static_cast<size_t>(map_of_truth[t])];
    om.found = true;
    om.map_id = mo.id;
    om.map_label = mo.label;
    om.map_confidence = mo.confidence;
    om.supporting_frames = mo.supporting_frames;
    om.label_correct = mo.label == truth_obj.label;
    om.match_fraction = fraction_of_truth[t];
    om.envelope_parts = static_cast<int>(mo.envelope.size());
    om.growth_factor = mo.envelope_stats.max_growth_factor;
    if (!mo.envelope.empty()) {
      om.centroid_error_m = (union_centroid(mo.envelope) - truth_obj.centroid).norm();
      size_t covered = 0;
      for (const auto& x : truth_obj.surface) covered += union_contains(mo.envelope, x) ? 1 : 0;
      om.coverage = truth_obj.surface.empty() ? 0.0 : static_cast<double>(covered) / truth_obj.surface.size();
      om.tightness = truth_obj.volume_m3 > 0 ? union_volume(mo.envelope, options.volume_samples, options.seed + t) / truth_obj.volume_m3 : 0.0;
    } else {
      om.centroid_error_m = (centroid(mo.cloud) - truth_obj.centroid).norm();
    }
    out.objects.push_back(om);
  }
  for (size_t m = 0; m < map.objects.size(); ++m)
    if (truth_of_map[m] < 0)
      out.spurious.push_back({map.objects[m].id, map.objects[m].label, map.objects[m].cloud.size()});
  return out;
}

nlohmann::json metrics_to_json(const MapMetrics& metrics) {
  using nlohmann::json;
  json objects = json::array();
  int found = 0, correct = 0;
  double min_coverage = 1.0;
  for (const auto& o : metrics.objects) {
    json j = {{"name", o.name}, {"label", o.label}, {"is_support", o.is_support}, {"found", o.found}};
    if (o.found) {
      ++found;
      correct += o.label_correct ? 1 : 0;
      if (!o.is_support) min_coverage = std::min(min_coverage, o.coverage);
      j.update({{"map_id", o.map_id}, {"map_label", o.map_label}, {"map_confidence", o.map_confidence},
                {"supporting_frames", o.supporting_frames}, {"label_correct", o.label_correct},
                {"match_fraction", o.match_fraction}, {"centroid_error_m", o.centroid_error_m},
                {"coverage", o.coverage}, {"buried_surface_samples", o.buried_surface_samples},
                {"tightness", o.tightness}, {"envelope_parts", o.envelope_parts},
                {"growth_factor", o.growth_factor}});
    } else if (!o.is_support) {
      min_coverage = 0.0;
    }
    objects.push_back(j);
  }
  json spurious = json::array();
  for (const auto& s : metrics.spurious) spurious.push_back({{"map_id", s.map_id}, {"label", s.label}, {"points", s.points}});
  return {{"objects", objects},
          {"missed", metrics.missed},
          {"spurious", spurious},
          {"summary",
           {{"true_objects", metrics.objects.size()},
            {"found", found},
            {"labels_correct", correct},
            {"missed", metrics.missed.size()},
            {"spurious", metrics.spurious.size()},
            {"min_coverage_non_support", min_coverage}}}};
}

}  // namespace semsafe::perception
