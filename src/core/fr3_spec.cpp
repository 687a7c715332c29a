#include "core/fr3_spec.h"

#include <algorithm>
#include <cmath>

namespace semsafe::fr3 {

double upper_velocity_limit(int j, double q) {
  const double braking = std::sqrt(std::max(0.0, 2.0 * kDdqDec[j] * (kQMax[j] - q)));
  return std::min(kDqMax[j], std::max(0.0, -kDqOffset[j] + braking));
}

double lower_velocity_limit(int j, double q) {
  const double braking = std::sqrt(std::max(0.0, 2.0 * kDdqDec[j] * (q - kQMin[j])));
  return std::max(-kDqMax[j], std::min(0.0, kDqOffset[j] - braking));
}

// Finger spheres: cuRobo's finger spheres (facts §4.3) moved into the hand frame with the finger
// joint origin at z = 0.0584 (facts §5) and each finger open 0.02 m (a held object's width).
const std::array<CollisionSphere, 61> kCollisionSpheres = {{
    {kLink0, 0, 0, 0.085, 0.03}, {kLink0, -0.1, 0, 0.085, 0.03},
    {kLink1, 0, -0.08, 0, 0.055}, {kLink1, 0, -0.03, 0, 0.06}, {kLink1, 0, 0, -0.12, 0.06}, {kLink1, 0, 0, -0.17, 0.06},
    {kLink2, 0, 0, 0.03, 0.055}, {kLink2, 0, 0, 0.08, 0.055}, {kLink2, 0, -0.12, 0, 0.055}, {kLink2, 0, -0.17, 0, 0.055},
    {kLink3, 0, 0, -0.06, 0.05}, {kLink3, 0, 0, -0.1, 0.06}, {kLink3, 0.08, 0.06, 0, 0.052}, {kLink3, 0.08, 0.02, 0, 0.052},
    {kLink4, 0, 0, 0.02, 0.052}, {kLink4, 0, 0, 0.06, 0.052}, {kLink4, -0.08, 0.095, 0, 0.055}, {kLink4, -0.08, 0.06, 0, 0.052},
    {kLink5, 0, 0.03, 0, 0.05}, {kLink5, 0, 0.082, 0, 0.05}, {kLink5, 0, 0, -0.22, 0.05}, {kLink5, 0, 0.052, -0.18, 0.04},
    {kLink5, 0.01, 0.08, -0.14, 0.022}, {kLink5, -0.01, 0.08, -0.14, 0.022},
    {kLink5, 0.01, 0.085, -0.11, 0.022}, {kLink5, -0.01, 0.085, -0.11, 0.022},
    {kLink5, 0.01, 0.09, -0.08, 0.022}, {kLink5, -0.01, 0.09, -0.08, 0.022},
    {kLink5, 0.01, 0.095, -0.05, 0.022}, {kLink5, -0.01, 0.095, -0.05, 0.022},
    {kLink5, 0, -0.009, 0, 0.05},
    {kLink6, 0.085, 0.035, 0, 0.045}, {kLink6, 0.085, 0, 0, 0.045}, {kLink6, 0.085, -0.015, 0, 0.045},
    {kLink7, 0, 0, 0.07, 0.045}, {kLink7, 0.02, 0.04, 0.08, 0.024}, {kLink7, 0.04, 0.02, 0.08, 0.024},
    {kLink7, 0.04, 0.06, 0.085, 0.02}, {kLink7, 0.06, 0.04, 0.085, 0.02},
    {kHand, 0, -0.075, 0.01, 0.023}, {kHand, 0, -0.045, 0.01, 0.023}, {kHand, 0, -0.015, 0.01, 0.023},
    {kHand, 0, 0.015, 0.01, 0.023}, {kHand, 0, 0.045, 0.01, 0.023}, {kHand, 0, 0.075, 0.01, 0.023},
    {kHand, 0, -0.08, 0.03, 0.022}, {kHand, 0, -0.045, 0.03, 0.022}, {kHand, 0, -0.015, 0.03, 0.022},
    {kHand, 0, 0.015, 0.03, 0.022}, {kHand, 0, 0.045, 0.03, 0.022}, {kHand, 0, 0.08, 0.03, 0.022},
    {kHand, 0, -0.08, 0.045, 0.022}, {kHand, 0, -0.045, 0.045, 0.022}, {kHand, 0, -0.015, 0.045, 0.022},
    {kHand, 0, 0.015, 0.045, 0.022}, {kHand, 0, 0.045, 0.045, 0.022}, {kHand, 0, 0.08, 0.045, 0.022},
    {kHand, 0, 0.03, 0.1014, 0.011}, {kHand, 0, 0.04, 0.0734, 0.011},
    {kHand, 0, -0.03, 0.1014, 0.011}, {kHand, 0, -0.04, 0.0734, 0.011},
}};

namespace {
// Excluded arm pairs (FD2 SRDF, facts §4.4); link8 (flange) has no spheres and is folded into hand.
constexpr std::array<std::array<int, 2>, 20> kExcluded = {{
    {0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {2, 6}, {3, 4},
    {3, 5}, {3, 6}, {3, 7}, {4, 5}, {4, 6}, {4, 7}, {5, 6}, {5, 7}, {6, 7},
}};
// SRDF hand pairs: hand-{link3, link4, link6, link7}.
constexpr std::array<int, 4> kHandExcluded = {3, 4, 6, 7};
}  // namespace

bool self_collision_excluded(int a, int b) {
  if (a == b) return true;
  if (a > b) std::swap(a, b);
  if (b == kHand) return std::find(kHandExcluded.begin(), kHandExcluded.end(), a) != kHandExcluded.end();
  return std::any_of(kExcluded.begin(), kExcluded.end(), [&](const auto& p) { return p[0] == a && p[1] == b; });
}

const char* body_name(int body) {
  static const char* const kNames[kNumBodies] = {"link0", "link1", "link2", "link3", "link4",
                                                 "link5", "link6", "link7", "hand"};
  return (body >= 0 && body < kNumBodies) ? kNames[body] : "unknown";
}

}  // namespace semsafe::fr3
