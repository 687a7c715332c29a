// Renders RGB, metric depth and instance segmentation of a MuJoCo scene headless (OSMesa), with
// the intrinsics and world pose of the camera that drew them.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>

#include "render/osmesa_context.h"
#include "render/rgbd_frame.h"
#include "sim/sim_model.h"

namespace semsafe::render {

// A look-at camera: it sits at `distance` from `lookat`, at the given azimuth (about world z,
// from +x) and elevation (negative looks down), as MuJoCo's free camera.
struct CameraView {
  Eigen::Vector3d lookat = Eigen::Vector3d(0.5, 0.0, 0.1);
  double distance_m = 1.4;
  double azimuth_deg = 180.0;
  double elevation_deg = -35.0;
};

class Renderer {
 public:
  // width x height must fit the model's offscreen buffer (sim::BuildOptions). Throws RenderError.
  Renderer(const sim::SimModel& model, int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws the state in `data` (kinematics must be current: mj_forward) from `view`.
  // Reuses out's buffers when sizes match.
  void render(const mjData* data, const CameraView& view, RgbdFrame& out);
  const Intrinsics& intrinsics() const { return intrinsics_; }
  // Shadows (on by default) change the colour image only: depth and segmentation come out the
  // same without them, so a scan that is only mapped can skip the shadow pass.
  void set_shadows(bool on) { shadows_ = on; }

 private:
  void draw(const mjData* data, mjvCamera& cam, bool segmentation);

  const sim::SimModel& sim_;
  int width_, height_;
  OsMesaContext gl_;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  Intrinsics intrinsics_;
  std::vector<unsigned char> rgb_;
  std::vector<float> depth_;
  bool shadows_ = true;
};

}  // namespace semsafe::render
