// Splits a non-convex object cloud into roughly convex parts before superquadric fitting (the
// paper's laptop: keyboard and screen), by RANSAC planes; the object's envelope is then the union of
// one superquadric per part.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "geometry/superquadric.h"
#include "perception/superquadric_fit.h"

namespace semsafe::perception {

using PointList = std::vector<Eigen::Vector3d>;

// A split takes the slab of points within slab_m of the dominant RANSAC plane as one part and the
// connected pieces of the rest as the others (laptop: keyboard | screen; table: top | each leg).
struct PartSplitOptions {
  double plane_threshold_m = 0.012;   // RANSAC inlier distance
  int ransac_iterations = 150;
  double slab_m = 0.045;              // half-thickness of the slab part (a 4 cm table top with its edges)
  double connect_radius_m = 0.02;     // points closer than about this are in one piece
  int min_part_points = 30;           // smaller pieces stay with the slab part
  double min_part_fraction = 0.1;     // of the points being split, for the slab part
  // A split is kept only if the parts' principal-axes boxes fill at most this share of the whole
  // cloud's box: an L-shape collapses to two slabs, a box or a cylinder does not.
  double max_volume_ratio = 0.6;
  int max_parts = 8;                  // per split
  int max_depth = 2;                  // splits of splits
  std::uint64_t seed = 0;
};

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit
  double offset = 0.0;                                  // normal . x + offset = 0
  double distance(const Eigen::Vector3d& x) const { return normal.dot(x) + offset; }
};

// Best plane by RANSAC (seeded local RNG) refined by least squares on its inliers; nullopt-like
// result through `found` when fewer than 3 points.
Plane fit_plane_ransac(const PointList& points, double threshold_m, int iterations, std::uint64_t seed, bool& found);

// Volume of the box spanned by the points along their principal axes, m^3.
double principal_box_volume(const PointList& points);

// Pieces of the cloud whose points connect through neighbours closer than about radius_m (cells of
// that size touching).
std::vector<PointList> connected_components(const PointList& points, double radius_m);

// Parts of the cloud (every input point in exactly one part); a single part when no split helps.
std::vector<PointList> split_into_parts(const PointList& points, const PartSplitOptions& options = {});

struct ObjectEnvelope {
  geometry::SuperquadricUnion parts;     // each encloses its part's points, inflated by the margin
  std::vector<SuperquadricFit> fits;     // per part, with the growth that was needed
  double max_growth_factor = 1.0;
  double max_growth_m = 0.0;
};

// split_into_parts, then one conservative Ceres fit per part. Throws std::invalid_argument for
// fewer than 4 points.
ObjectEnvelope fit_object_envelope(const PointList& points, double margin_m, const PartSplitOptions& split = {},
                                   const SuperquadricFitOptions& fit = {});

}  // namespace semsafe::perception
