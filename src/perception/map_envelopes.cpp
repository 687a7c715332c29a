#include "perception/map_envelopes.h"

#include <algorithm>
#include <stdexcept>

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

}  // namespace

void fit_map_envelopes(MapResult& map, const EnvelopeOptions& options) {
  for (MapObject& o : map.objects) {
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
      env = fit_object_envelope(pts, options.margin_m, options.split, options.fit);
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
