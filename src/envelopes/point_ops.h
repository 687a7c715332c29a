// Point-set operations the envelope stage builds its relation regions from. Each growth is
// conservative for a convex envelope fitted to the result: the convex hull of the output holds the
// exact grown set (ball, horizontal disk or ray sweep) of every input point.
#pragma once

#include <string>

#include "envelopes/envelope_fitter.h"

namespace semsafe::envelopes {

struct Workspace {                     // the robot's reachable box (world frame, m)
  Eigen::Vector3d min = Eigen::Vector3d(-0.2, -0.8, 0.0);
  Eigen::Vector3d max = Eigen::Vector3d(1.0, 0.8, 1.2);
};

// Throws std::invalid_argument("WHERE: ...") for fewer than 4 points or a non-finite coordinate.
void check_points(const PointSet& points, const std::string& where);

// p + r/rho * d for the 26 cube directions d (rho = 0.88645, the inradius of their hull): the
// hull holds the ball of radius r around p. r = 0 returns the points.
PointSet grow_all_directions(const PointSet& points, double r);
// p + r/cos(pi/8) * (cos k pi/4, sin k pi/4, 0), k = 0..7, and p: the hull holds the horizontal
// disk of radius r around p.
PointSet grow_horizontally(const PointSet& points, double r);
// p and p + (0, 0, dz) for every p (dz may be negative).
PointSet extrude_vertically(const PointSet& points, double dz);
// p and the point where the ray p + t d (t >= 0, d a unit vector) leaves the workspace box
// (p itself when p is outside or on the boundary).
PointSet sweep_to_workspace(const PointSet& points, const Eigen::Vector3d& direction, const Workspace& ws);
// p and (p.x, p.y, z) for every p.
PointSet copy_at_height(const PointSet& points, double z);

struct Bounds { Eigen::Vector3d min, max; };
Bounds bounds_of(const PointSet& points);
PointSet concatenate(const std::vector<PointSet>& sets);
// The 8 corners of an axis-aligned box.
PointSet box_corners(const Bounds& b);

}  // namespace semsafe::envelopes
