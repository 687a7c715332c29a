// What a scene file or the held-object catalogue may describe: a tabletop or a kitchen counter in
// front of the FR3 (reach 0.855 m), and objects a hand can carry. Values beyond these limits are
// typos or hostile input, refused with the limit named, before MuJoCo or the perception stages
// spend minutes on them.
#pragma once

#include <cstddef>

namespace semsafe::sim::limits {

// A part's half-extent (box/ellipsoid half-size, cylinder radius or half-height, sphere radius).
// The kitchen's counter, the largest part of the scenes, is 0.85 m; 2 m is a 4 m long wall or
// counter, more than the camera sees. 1 mm is thinner than anything modelled (a held cup's water
// layer is 2 mm) and keeps surface sampling and contacts meaningful.
inline constexpr double kMinHalfExtent_m = 0.001;
inline constexpr double kMaxHalfExtent_m = 2.0;

// An object's position and its parts' centres, from the robot base (the world origin). The kitchen
// places its wall cabinet 0.95 m away; 3 m is about 3.5 reaches: room for furniture the arm cannot
// touch but the scan sees, and no further (an object 50 m away is a typo).
inline constexpr double kMaxDistanceFromBase_m = 3.0;

// Seeded placement noise ("randomize"): a few centimetres in the scenes; beyond half a metre an
// object is no longer where the scene says.
inline constexpr double kMaxRandomizeXy_m = 0.5;
inline constexpr double kMaxRandomizeYaw_deg = 180.0;
// Angles (yaw_deg, euler_deg): one turn either way is all a written angle needs.
inline constexpr double kMaxAbsAngle_deg = 360.0;

// How many objects and parts: the scenes have at most 9 objects of at most 5 parts. MuJoCo's
// compiler overflows its stack somewhere past 10 000 bodies (after most of a minute); 256
// objects and 1024 parts in all stay far below and above any real scene.
inline constexpr std::size_t kMaxObjects = 256;
inline constexpr std::size_t kMaxPartsPerObject = 64;
inline constexpr std::size_t kMaxPartsPerScene = 1024;

// Names and labels appear in messages, MJCF and file names: short and printable.
inline constexpr std::size_t kMaxNameLength = 64;

// The scan orbit's camera distance from its look-at point (the kitchen uses 1.9 m).
inline constexpr double kMaxScanDistance_m = 10.0;

// Held objects: the FR3's payload is 3 kg; a held part stays within a hand's span of the TCP.
inline constexpr double kMaxHeldMass_kg = 3.0;
inline constexpr double kMaxHeldHalfExtent_m = 0.3;
inline constexpr double kMaxHeldOffset_m = 0.5;
inline constexpr std::size_t kMaxHeldParts = 16;

}  // namespace semsafe::sim::limits
