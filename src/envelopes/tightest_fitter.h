// TightestFitter: runs several conservative fitters on a part and keeps the smallest envelope.
// Every candidate already encloses the points with the margin (the EnvelopeFitter contract), so
// choosing by volume keeps the guarantee while dropping a least-squares fit that had to grow a
// lot (a balloon with its string, a thin roll seen from one side) in favour of a tight box.
#pragma once

#include <memory>
#include <vector>

#include "envelopes/envelope_fitter.h"

namespace semsafe::envelopes {

class TightestFitter final : public EnvelopeFitter {
 public:
  // At least one candidate; throws std::invalid_argument otherwise.
  explicit TightestFitter(std::vector<std::unique_ptr<EnvelopeFitter>> candidates);
  // The candidate result of least volume; a candidate that throws is skipped unless all do.
  geometry::Superquadric fit(const PointSet& points, double margin_m) const override;

 private:
  std::vector<std::unique_ptr<EnvelopeFitter>> candidates_;
};

}  // namespace semsafe::envelopes
