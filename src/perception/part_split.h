// Splits a non-convex object cloud into roughly convex parts before superquadric fitting (the
// paper's laptop: keyboard and screen), by RANSAC planes; the object's envelope is then the union of
// one superquadric per part.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "geometry/superquadric.h"
#include "perception/free_space.h"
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
  // With the cameras that saw the object: a split is kept only if at least this share of the space
  // it gives up (inside the cloud's hull, outside every part's box) was seen empty (free_space.h).
  // A box seen from a few sides is a shell of faces with the shape of a split, but its inside was
  // never seen through and may be solid. Without cameras the shape alone decides.
  double min_seen_empty_share = 0.5;
  int max_parts = 8;                  // per split
  int max_depth = 2;                  // splits of splits
  // Slender tails (a balloon's string): along the world z axis or a principal axis, a run of slices
  // at one end of the cloud whose cross-section is at most slender_max_width_m wide (empty slices,
  // gaps in a thin string, count as slender), at least slender_min_length_m long, beside a body at
  // least slender_body_ratio times wider, becomes a part of its own.
  bool split_slender_tails = true;
  double slender_slice_m = 0.02;
  double slender_max_width_m = 0.05;
  double slender_min_length_m = 0.08;
  double slender_body_ratio = 2.5;
  int slender_min_points = 8;
  // Thin structures fade out of depth images before they end (a 4 mm string at 1.7 m is under a
  // pixel at 320x240), so the envelope of a tail reaches this far beyond its last observed point.
  double slender_end_extension_m = 0.1;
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

struct SlenderTail {
  PointList points;
  Eigen::Vector3d outward = Eigen::Vector3d::UnitZ();   // unit, from the body toward the free end
};
struct TailSplit {
  PointList body;
  std::vector<SlenderTail> tails;
};
// Splits slender tails off the ends of the cloud (see PartSplitOptions); no tails when there is none.
TailSplit find_slender_tails(const PointList& points, const PartSplitOptions& options = {});
// The height of the surface beneath a point (the highest other map surface below it, near its x, y),
// if there is one: where a hanging string may reach down to.
using FloorBelow = std::function<std::optional<double>(const Eigen::Vector3d& point)>;

// The tail's points plus copies of those within one slice of its free end, moved extension_m
// further out: what the tail's envelope has to enclose. A tail hanging down (outward z < -0.7)
// reaches at least down to the floor beneath its end when floor_below knows one.
PointList with_extended_free_end(const SlenderTail& tail, double extension_m, double slice_m,
                                 const FloorBelow& floor_below = {});

// Parts of the cloud (every input point in exactly one part); a single part when no split helps.
// Slender tails are split off first, then the rest is split by planes. `cameras`: the centres of the
// cameras that saw the object (MapObject::viewpoints), for the free-space check of each split.
std::vector<PointList> split_into_parts(const PointList& points, const PartSplitOptions& options = {},
                                        const Viewpoints& cameras = {});

struct ObjectEnvelope {
  geometry::SuperquadricUnion parts;     // each encloses its part's points, inflated by the margin
  std::vector<SuperquadricFit> fits;     // per part, with the growth that was needed
  double max_growth_factor = 1.0;
  double max_growth_m = 0.0;
};

// split_into_parts, then one conservative Ceres fit per part (a slender tail's with its free end
// extended, see PartSplitOptions). Throws std::invalid_argument for fewer than 4 points.
ObjectEnvelope fit_object_envelope(const PointList& points, double margin_m, const PartSplitOptions& split = {},
                                   const SuperquadricFitOptions& fit = {}, const FloorBelow& floor_below = {},
                                   const Viewpoints& cameras = {});

}  // namespace semsafe::perception
