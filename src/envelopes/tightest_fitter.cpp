#include "envelopes/tightest_fitter.h"

#include <stdexcept>
#include <string>

namespace semsafe::envelopes {

TightestFitter::TightestFitter(std::vector<std::unique_ptr<EnvelopeFitter>> candidates)
    : candidates_(std::move(candidates)) {
  if (candidates_.empty()) throw std::invalid_argument("TightestFitter: no candidate fitters");
  for (const auto& c : candidates_)
    if (!c) throw std::invalid_argument("TightestFitter: a candidate fitter is null");
}

geometry::Superquadric TightestFitter::fit(const PointSet& points, double margin_m) const {
  bool have = false;
  geometry::Superquadric best;
  double best_volume = 0.0;
  std::string last_error;
  for (const auto& c : candidates_) {
    try {
      const geometry::Superquadric sq = c->fit(points, margin_m);
      const double v = sq.volume();
      if (!have || v < best_volume) {
        best = sq;
        best_volume = v;
        have = true;
      }
    } catch (const std::invalid_argument& e) {
      last_error = e.what();
    }
  }
  if (!have) throw std::invalid_argument(last_error);
  return best;
}

}  // namespace semsafe::envelopes
