// Scene descriptions: the objects of a tabletop or kitchen scene with semantic labels and
// ground-truth geometry, read from scenes/<name>.json, with seeded placement randomisation.
// The MJCF for MuJoCo is generated from this one description (sim/mjcf_builder.h).
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/primitive.h"

namespace semsafe::sim {

struct SceneError : std::runtime_error { using std::runtime_error::runtime_error; };

struct SceneObject {
  std::string name;                 // unique in the scene, e.g. "laptop", "balloon_2"
  std::string label;                // semantic class (ScanNet200-style), e.g. "laptop"
  int instance_id = 0;              // 1..N, as written into segmentation images
  bool is_support = false;          // the table or counter the others stand on
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();   // object frame in world, after placement
  std::vector<Primitive> parts;     // world-frame parts

  bool contains(const Eigen::Vector3d& x) const;
  double distance(const Eigen::Vector3d& x) const;   // min over parts (m, negative inside)
  double volume() const;                              // sum of part volumes (parts do not overlap)
  std::vector<Eigen::Vector3d> sample_surface(double spacing_m) const;
};

struct Workspace {                  // the robot's reachable box; "above" extends to max.z()
  Eigen::Vector3d min = Eigen::Vector3d(-0.2, -0.8, 0.0);
  Eigen::Vector3d max = Eigen::Vector3d(1.0, 0.8, 1.2);
};

// Where a handheld RGB-D scan of the scene goes (an orbit around a point; see render/camera_trajectory.h).
struct ScanOrbit {
  Eigen::Vector3d lookat = Eigen::Vector3d(0.5, 0.0, 0.15);   // m, world
  double distance_m = 1.5;
  double azimuth_start_deg = 110.0;   // MuJoCo free-camera azimuth: 180 looks from +x back at the robot
  double azimuth_end_deg = 250.0;
  double elevation_min_deg = -50.0;   // elevation oscillates once over the sweep
  double elevation_max_deg = -25.0;
};

struct SceneDescription {
  std::string name, description, source_path;
  std::uint64_t seed = 0;
  std::vector<SceneObject> objects;
  Workspace workspace;
  ScanOrbit scan;                   // optional "scan" block of the scene file

  const SceneObject* find(std::string_view object_name) const;
  const SceneObject* find_instance(int instance_id) const;
  std::vector<std::string> labels() const;   // distinct labels in object order (support included)
};

// The scenes directory: $SEMSAFE_DATA_DIR/scenes if set, else the source tree's scenes/.
std::string scenes_dir();
std::string models_dir();
std::vector<std::string> list_scenes();      // names of scenes/*.json, sorted

// Loads a scene by name (scenes/<name>.json) or path and places its objects. seed 0 keeps the
// nominal layout; any other seed draws each object's offset within its "randomize" ranges,
// redrawing (bounded) when two non-support objects would overlap. Throws SceneError naming the
// file and the field.
SceneDescription load_scene(const std::string& name_or_path, std::uint64_t seed = 0);
SceneDescription parse_scene(const std::string& json_text, const std::string& source, std::uint64_t seed);

}  // namespace semsafe::sim
