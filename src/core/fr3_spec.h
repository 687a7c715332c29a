// Franka Research 3 specification: kinematics, limits and collision spheres, from
// ../shared/fr3_facts.md (sections cited beside each table). One source of these numbers for the
// MJCF tests, the filter's kinematics and the real-time layer.
#pragma once

#include <array>

namespace semsafe::fr3 {

inline constexpr int kDof = 7;
using JointArray = std::array<double, kDof>;

// Modified DH (Craig), facts §1.1: T_i = RotX(alpha) TransX(a) RotZ(theta_i) TransZ(d).
struct DhRow { double a, d, alpha; };
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr std::array<DhRow, kDof> kDh = {{
    {0.0, 0.333, 0.0},
    {0.0, 0.0, -kPi / 2},
    {0.0, 0.316, kPi / 2},
    {0.0825, 0.0, kPi / 2},
    {-0.0825, 0.384, -kPi / 2},
    {0.0, 0.0, kPi / 2},
    {0.088, 0.0, kPi / 2},
}};
inline constexpr double kFlangeD = 0.107;          // link7 -> flange along z (facts §1.1)
inline constexpr double kHandYaw = -kPi / 4;       // flange -> hand rotation about z (facts §1.3)
inline constexpr double kTcpOffset = 0.1034;       // hand -> TCP along z (facts §1.3)

// Joint limits, set A (DOCS 2025-10, facts §2.1/§2.2): the current official FR3 table.
inline constexpr JointArray kQMin = {-2.9007, -1.8361, -2.9007, -3.0770, -2.8763, 0.4398, -3.0508};
inline constexpr JointArray kQMax = {2.9007, 1.8361, 2.9007, -0.1169, 2.8763, 4.6216, 3.0508};
inline constexpr JointArray kDqMax = {2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26};       // rad/s
inline constexpr JointArray kDdqMax = {10, 10, 10, 10, 10, 10, 10};                    // rad/s^2
inline constexpr JointArray kDddqMax = {5000, 5000, 5000, 5000, 5000, 5000, 5000};     // rad/s^3
inline constexpr JointArray kTauMax = {87, 87, 87, 87, 12, 12, 12};                    // N m
// Position-dependent velocity limit parameters (facts §2.1).
inline constexpr JointArray kDqOffset = {0.6599, 0.2517, 0.2000, 0.3533, 0.5757, 0.4878, 0.4628};
inline constexpr JointArray kDdqDec = {6.0, 2.585, 3.5, 4.0, 17.0, 5.5, 17.0};

// Keyframes (facts §1.4).
inline constexpr JointArray kHome = {0, 0, 0, -1.57079, 0, 1.57079, -0.7853};
inline constexpr JointArray kReady = {0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4};

// Upper and lower position-dependent joint velocity limits at q (facts §2.1), rad/s.
double upper_velocity_limit(int joint, double q);
double lower_velocity_limit(int joint, double q);

// Collision spheres (cuRobo's Panda-fitted set, facts §4.3; the FR3 frames are the same).
// Bodies: 0..7 = link0..link7, 8 = hand (hand frame = flange rotated by kHandYaw).
enum Body : int { kLink0 = 0, kLink1, kLink2, kLink3, kLink4, kLink5, kLink6, kLink7, kHand, kNumBodies };
struct CollisionSphere { int body; double x, y, z, radius; };
extern const std::array<CollisionSphere, 61> kCollisionSpheres;  // 57 arm+hand + 4 finger spheres

// Body pairs that are never checked for self-collision (facts §4.4, FD2 SRDF, plus hand pairs).
bool self_collision_excluded(int body_a, int body_b);

const char* body_name(int body);   // "link0".."link7", "hand"

}  // namespace semsafe::fr3
