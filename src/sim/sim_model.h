// The compiled MuJoCo model of one scene with the FR3 and its held object. The model is fixed for
// a run; per-step state lives in mjData owned by the caller (the MuJoCo split of model and data).
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sim/held_object.h"
#include "sim/scene.h"

namespace semsafe::sim {

inline constexpr int kRobotInstance = 65535;   // segmentation id of robot and held-object pixels

struct BuildOptions {
  int offscreen_width = 1280;    // the largest image the renderer may draw
  int offscreen_height = 960;
};

class SimModel {
 public:
  // Generates the MJCF (sim/mjcf_builder.h), compiles it and indexes it. Throws SceneError with
  // MuJoCo's message on failure.
  static std::unique_ptr<SimModel> build(const SceneDescription& scene, const HeldObject& held,
                                         const BuildOptions& options = {});
  // Loads a standalone MJCF file (e.g. models/fr3.xml). Throws SceneError naming the file.
  static std::unique_ptr<SimModel> load_file(const std::string& path);
  ~SimModel();
  SimModel(const SimModel&) = delete;
  SimModel& operator=(const SimModel&) = delete;

  const mjModel* model() const { return model_; }
  // Segmentation instance of a geom: 0 none, 1..N scene object, kRobotInstance robot/held object.
  int instance_of_geom(int geom_id) const { return geom_instance_[geom_id]; }
  int tcp_site() const { return tcp_site_; }
  int arm_qpos(int joint) const { return arm_qpos_[joint]; }   // qpos address of joint1..7 (0-based)
  int arm_dof(int joint) const { return arm_dof_[joint]; }
  int keyframe(const std::string& name) const;                 // -1 if absent
  // "fr3.xml@<hash> scene=<name> seed=<n> held=<name> mjcf@<hash>": goes into every result.
  const std::string& identity() const { return identity_; }

 private:
  SimModel(mjModel* m, std::string identity);
  void index(const SceneDescription* scene);

  mjModel* model_ = nullptr;
  std::vector<int> geom_instance_;
  int tcp_site_ = -1;
  std::array<int, 7> arm_qpos_{}, arm_dof_{};
  std::string identity_;
};

}  // namespace semsafe::sim
