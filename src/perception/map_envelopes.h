// Superquadric envelopes for every object of a map: part splitting and conservative Ceres fits,
// with the envelope stage's bounding fitter (and a warning) for objects too small or failing to fit.
#pragma once

#include "perception/object_map.h"
#include "perception/part_split.h"
#include "perception/superquadric_fit.h"

namespace semsafe::perception {

struct EnvelopeOptions {
  double margin_m = 0.02;      // added to every half-extent after the points are enclosed
  PartSplitOptions split;
  SuperquadricFitOptions fit;
};

// Fills object.envelope and object.envelope_stats for every object of the map; never leaves an
// object without an envelope: one with fewer than 4 points, or whose fit throws, gets the
// envelopes::BoundingSuperquadricFitter box around its points (margin balls included), with a
// warning naming it. Throws std::invalid_argument for an object without any point.
void fit_map_envelopes(MapResult& map, const EnvelopeOptions& options = {});

}  // namespace semsafe::perception
