#include "perception/map_envelopes.h"

#include <algorithm>
#include <stdexcept>

namespace semsafe::perception {

geometry::Superquadric bounding_box_envelope(const Cloud& points, double margin_m) {
  if (points.empty()) throw std::invalid_argument("bounding box envelope: no points");
  const AxisBox b = bounds(points);
  geometry::Superquadric sq;
  sq.center = (0.5 * (b.min + b.max)).cast<double>();
  sq.scale = (0.5 * (b.max - b.min)).cast<double>().cwiseMax(0.002);
  sq.eps1 = sq.eps2 = 0.1;
  double s = 1.0;
  for (const auto& p : points) s = std::max(s, scale_factor_to_contain(sq, p.cast<double>()));
  sq.scale *= s * (1.0 + 1e-9);
  return sq.inflated(margin_m);
}

void fit_map_envelopes(MapResult& map, const EnvelopeOptions& options) {
  for (MapObject& o : map.objects) {
    o.envelope.clear();
    o.envelope_stats = EnvelopeStats{};
    o.envelope_stats.margin_m = options.margin_m;
    if (o.cloud.size() < 4) {
      o.envelope.push_back(bounding_box_envelope(o.cloud, options.margin_m));
      o.envelope_stats.parts = 1;
      o.envelope_stats.bounding_box_fallback = true;
      map.warnings.push_back("object " + std::to_string(o.id) + " (\"" + o.label + "\"): only " +
                             std::to_string(o.cloud.size()) + " points, envelope is their bounding box");
      continue;
    }
    PointList pts;
    pts.reserve(o.cloud.size());
    for (const auto& p : o.cloud) pts.push_back(p.cast<double>());
    const ObjectEnvelope env = fit_object_envelope(pts, options.margin_m, options.split, options.fit);
    o.envelope = env.parts;
    o.envelope_stats.parts = static_cast<int>(env.parts.size());
    o.envelope_stats.max_growth_factor = env.max_growth_factor;
    o.envelope_stats.max_growth_m = env.max_growth_m;
    for (const auto& f : env.fits) o.envelope_stats.rms_residual_m = std::max(o.envelope_stats.rms_residual_m, f.rms_residual_m);
  }
}

}  // namespace semsafe::perception
