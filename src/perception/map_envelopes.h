// Superquadric envelopes for every object of a map: part splitting and conservative Ceres fits,
// with a bounding-box fallback (and a warning) for objects too small to fit.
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
// object without an envelope.
void fit_map_envelopes(MapResult& map, const EnvelopeOptions& options = {});

// The axis-aligned box superquadric (eps 0.1) around the points, grown to enclose them, inflated.
geometry::Superquadric bounding_box_envelope(const Cloud& points, double margin_m);

}  // namespace semsafe::perception
