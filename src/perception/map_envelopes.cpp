#include "perception/map_envelopes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "envelopes/bounding_fitter.h"

namespace semsafe::perception {
namespace {

// The bounding fitter wants at least 4 points; repeating points leaves the set (and so the
// enclosure) unchanged.
geometry::Superquadric bounding_envelope(const PointList& points, double margin_m) {
  PointList padded = points;
  for (size_t i = 0; padded.size() < 4; ++i) padded.push_back(points[i % points.size()]);
  return envelopes::BoundingSuperquadricFitter().fit(padded, margin_m);
}

void use_bounding_fallback(MapResult& map, MapObject& o, const PointList& pts, double margin_m, const std::string& why) {
  o.envelope.assign(1, bounding_envelope(pts, margin_m));
  o.envelope_stats = EnvelopeStats{};
  o.envelope_stats.margin_m = margin_m;
  o.envelope_stats.parts = 1;
  o.envelope_stats.bounding_box_fallback = true;
  map.warnings.push_back("object " + std::to_string(o.id) + " (\"" + o.label + "\"): " + why +
                         ", envelope is the bounding superquadric of its points");
}

// Per 5 cm column of the map, the highest point of each object in it: what lies beneath a
// hanging string.
class HeightColumns {
 public:
  static constexpr double kCell = 0.05;   // m
  explicit HeightColumns(const MapResult& map) {
    for (size_t i = 0; i < map.objects.size(); ++i)
      for (const auto& p : map.objects[i].cloud) {
        auto& column = columns_[key(p.x(), p.y())];
        auto it = std::find_if(column.begin(), column.end(), [i](const auto& e) { return e.first == i; });
        if (it == column.end()) column.emplace_back(i, p.z());
        else it->second = std::max(it->second, p.z());
      }
  }
  // Highest top of another object below p within one column around p's.
  std::optional<double> floor_below(const Eigen::Vector3d& p, size_t self) const {
    std::optional<double> best;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = columns_.find(key(p.x() + dx * kCell, p.y() + dy * kCell));
        if (it == columns_.end()) continue;
        for (const auto& [object, top] : it->second)
          if (object != self && top < p.z() && (!best || top > *best)) best = top;
      }
    return best;
  }

 private:
  static std::int64_t key(double x, double y) {
    return (static_cast<std::int64_t>(std::floor(x / kCell)) << 32) ^ (static_cast<std::int64_t>(std::floor(y / kCell)) & 0xffffffff);
  }
  std::unordered_map<std::int64_t, std::vector<std::pair<size_t, float>>> columns_;
};

}  // namespace

void fit_map_envelopes(MapResult& map, const EnvelopeOptions& options) {
  const HeightColumns columns(map);
  for (size_t index = 0; index < map.objects.size(); ++index) {
    MapObject& o = map.objects[index];
    if (o.cloud.empty())
      throw std::invalid_argument("object " + std::to_string(o.id) + " (\"" + o.label + "\"): no points to enclose");
    o.envelope.clear();
    o.envelope_stats = EnvelopeStats{};
    o.envelope_stats.margin_m = options.margin_m;
    PointList pts;
    pts.reserve(o.cloud.size());
    for (const auto& p : o.cloud) pts.push_back(p.cast<double>());
    if (pts.size() < 4) {
      use_bounding_fallback(map, o, pts, options.margin_m, "only " + std::to_string(pts.size()) + " points");
      continue;
    }
    ObjectEnvelope env;
    try {
      // A string hanging from this object may reach down to whatever lies beneath it.
      const FloorBelow floor = [&columns, index](const Eigen::Vector3d& p) { return columns.floor_below(p, index); };
      env = fit_object_envelope(pts, options.margin_m, options.split, options.fit, floor, o.viewpoints);
    } catch (const std::exception& e) {
      use_bounding_fallback(map, o, pts, options.margin_m, std::string("superquadric fit failed (") + e.what() + ")");
      continue;
    }
    o.envelope = env.parts;
    o.envelope_stats.parts = static_cast<int>(env.parts.size());
    o.envelope_stats.max_growth_factor = env.max_growth_factor;
    o.envelope_stats.max_growth_m = env.max_growth_m;
    for (const auto& f : env.fits) o.envelope_stats.rms_residual_m = std::max(o.envelope_stats.rms_residual_m, f.rms_residual_m);
  }
}

}  // namespace semsafe::perception
