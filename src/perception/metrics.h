// Per-object quality of a map against ground truth: label, centroid error, coverage of the true
// surface by the envelope (the safety-relevant number: target 100%), tightness, plus missed and
// spurious objects. Ground truth is abstract here; scene_truth.h builds it from a sim scene.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "perception/object_map.h"

namespace semsafe::perception {

struct TruthObject {
  std::string name, label;
  bool is_support = false;
  std::function<bool(const Eigen::Vector3d&)> contains;
  std::function<double(const Eigen::Vector3d&)> distance;   // m, <= 0 inside
  double volume_m3 = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();         // volume-weighted
  std::vector<Eigen::Vector3d> surface;                       // samples for coverage
  size_t buried_surface_samples = 0;   // left out of `surface`: on or in another object (see scene_truth.h)
};

struct MetricsOptions {
  double match_distance_m = 0.02;   // a map point "belongs" to a true object within this distance
  double min_match_fraction = 0.5;  // share of a map object's points that must belong to match
  int volume_samples = 20000;       // Monte Carlo samples for the volume of a multi-part envelope
  std::uint64_t seed = 0;
};

struct ObjectMetrics {
  std::string name, label;          // ground truth
  bool is_support = false;
  bool found = false;
  int map_id = -1;
  std::string map_label;
  double map_confidence = 0.0;
  int supporting_frames = 0;
  bool label_correct = false;
  double match_fraction = 0.0;      // of the map object's points near this object
  double centroid_error_m = 0.0;    // envelope centroid (volume-weighted) vs true centroid
  double coverage = 0.0;            // share of true surface samples inside the envelope
  size_t buried_surface_samples = 0;  // of the true surface, on or in another object: not counted
  double tightness = 0.0;           // envelope volume / true volume
  int envelope_parts = 0;
  double growth_factor = 1.0;
};

struct SpuriousObject {
  int map_id = -1;
  std::string label;
  size_t points = 0;
};

struct MapMetrics {
  std::vector<ObjectMetrics> objects;     // one per true object, in truth order
  std::vector<std::string> missed;        // true objects without a map object
  std::vector<SpuriousObject> spurious;   // map objects without a true object
};

MapMetrics evaluate_map(const MapResult& map, const std::vector<TruthObject>& truth, const MetricsOptions& options = {});
nlohmann::json metrics_to_json(const MapMetrics& metrics);

// Envelope union helpers used by the metrics.
bool union_contains(const geometry::SuperquadricUnion& u, const Eigen::Vector3d& x);
double union_volume(const geometry::SuperquadricUnion& u, int samples, std::uint64_t seed);
Eigen::Vector3d union_centroid(const geometry::SuperquadricUnion& u);

}  // namespace semsafe::perception
