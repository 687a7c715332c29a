// Test helpers: surface samples of boxes, as the scene sampler or a perception map would give.
#pragma once

#include <Eigen/Geometry>

#include "envelopes/envelope_fitter.h"

namespace semsafe::envelopes::testing {

// Points on the surface of a box (centre, half-extents, optional rotation) on a grid of spacing.
inline PointSet box_surface(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double spacing = 0.02,
                            const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  PointSet out;
  Eigen::Vector3i n;
  for (int i = 0; i < 3; ++i) n[i] = std::max(1, static_cast<int>(std::ceil(2 * half[i] / spacing)));
  for (int ix = 0; ix <= n.x(); ++ix)
    for (int iy = 0; iy <= n.y(); ++iy)
      for (int iz = 0; iz <= n.z(); ++iz) {
        if (ix != 0 && ix != n.x() && iy != 0 && iy != n.y() && iz != 0 && iz != n.z()) continue;   // interior
        const Eigen::Vector3d local(-half.x() + 2 * half.x() * ix / n.x(), -half.y() + 2 * half.y() * iy / n.y(),
                                    -half.z() + 2 * half.z() * iz / n.z());
        out.push_back(center + R * local);
      }
  return out;
}

}  // namespace semsafe::envelopes::testing
