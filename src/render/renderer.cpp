#include "render/renderer.h"

#include <cstring>
#include <string>

namespace semsafe::render {
namespace {

Eigen::Isometry3d camera_pose(const mjvGLCamera& c) {
  const Eigen::Vector3d forward = Eigen::Vector3f(c.forward[0], c.forward[1], c.forward[2]).cast<double>().normalized();
  const Eigen::Vector3d up = Eigen::Vector3f(c.up[0], c.up[1], c.up[2]).cast<double>().normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = forward.cross(up).normalized();   // x right
  T.linear().col(1) = -up;                              // y down
  T.linear().col(2) = forward;                          // z forward
  T.translation() = Eigen::Vector3f(c.pos[0], c.pos[1], c.pos[2]).cast<double>();
  return T;
}

}  // namespace

Renderer::Renderer(const sim::SimModel& sim, int width, int height)
    : sim_(sim), width_(width), height_(height), gl_(width, height) {
  const mjModel* m = sim.model();
  if (width <= 0 || height <= 0 || width > m->vis.global.offwidth || height > m->vis.global.offheight)
    throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " does not fit the offscreen buffer " + std::to_string(m->vis.global.offwidth) + "x" +
                      std::to_string(m->vis.global.offheight));
  mjv_defaultScene(&scene_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(m, &scene_, 2000);
  mjr_makeContext(m, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RenderError("OSMesa: offscreen framebuffer not supported");
  }
  rgb_.resize(static_cast<size_t>(width) * height * 3);
  depth_.resize(static_cast<size_t>(width) * height);
  intrinsics_.width = width;
  intrinsics_.height = height;
  intrinsics_.near_m = m->vis.map.znear * m->stat.extent;
  intrinsics_.far_m = m->vis.map.zfar * m->stat.extent;
}

Renderer::~Renderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void Renderer::draw(const mjData* data, mjvCamera& cam, bool segmentation) {
  // mjv_updateScene takes a non-const mjData but only reads it.
  mjv_updateScene(sim_.model(), const_cast<mjData*>(data), &option_, nullptr, &cam, mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SEGMENT] = segmentation;
  scene_.flags[mjRND_IDCOLOR] = segmentation;
  scene_.flags[mjRND_SHADOW] = shadows_ && !segmentation;
  scene_.flags[mjRND_SKYBOX] = 0;
  mjr_render(mjrRect{0, 0, width_, height_}, &scene_, &context_);
}

void Renderer::render(const mjData* data, const CameraView& view, RgbdFrame& out) {
  gl_.make_current();
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) cam.lookat[i] = view.lookat[i];
  cam.distance = view.distance_m;
  cam.azimuth = view.azimuth_deg;
  cam.elevation = view.elevation_deg;

  out.color.create(height_, width_, CV_8UC3);
  out.depth_m.create(height_, width_, CV_32FC1);
  out.seg.create(height_, width_, CV_16UC1);

  // Pass 1: colour and depth. OpenGL's rows run bottom-up; images run top-down.
  draw(data, cam, false);
  mjr_readPixels(rgb_.data(), depth_.data(), mjrRect{0, 0, width_, height_}, &context_);
  const mjvGLCamera glcam = mjv_averageCamera(&scene_.camera[0], &scene_.camera[1]);
  const double n = glcam.frustum_near, f = glcam.frustum_far;
  for (int r = 0; r < height_; ++r) {
    const int src = height_ - 1 - r;
    std::memcpy(out.color.ptr(r), &rgb_[static_cast<size_t>(src) * width_ * 3], static_cast<size_t>(width_) * 3);
    float* drow = out.depth_m.ptr<float>(r);
    for (int c = 0; c < width_; ++c) {
      const double z = depth_[static_cast<size_t>(src) * width_ + c];
      drow[c] = z >= 1.0 ? 0.0f : static_cast<float>(n * f / (f - z * (f - n)));
    }
  }

  // Pass 2: segmentation, colour = segid + 1 of the scene's geom list.
  draw(data, cam, true);
  mjr_readPixels(rgb_.data(), nullptr, mjrRect{0, 0, width_, height_}, &context_);
  for (int r = 0; r < height_; ++r) {
    const int src = height_ - 1 - r;
    auto* srow = out.seg.ptr<std::uint16_t>(r);
    for (int c = 0; c < width_; ++c) {
      const unsigned char* p = &rgb_[(static_cast<size_t>(src) * width_ + c) * 3];
      const int segid = (p[0] | (p[1] << 8) | (p[2] << 16)) - 1;
      std::uint16_t id = 0;
      if (segid >= 0 && segid < scene_.ngeom && scene_.geoms[segid].objtype == mjOBJ_GEOM)
        id = static_cast<std::uint16_t>(sim_.instance_of_geom(scene_.geoms[segid].objid));
      srow[c] = id;
    }
  }

  // Intrinsics from the frustum MuJoCo used (left/right follow the aspect ratio).
  const double top = glcam.frustum_top, bottom = glcam.frustum_bottom;
  const double half_width = 0.5 * (top - bottom) * width_ / height_;
  intrinsics_.fy = n * height_ / (top - bottom);
  intrinsics_.fx = n * width_ / (2.0 * half_width);
  intrinsics_.cx = width_ * (half_width - glcam.frustum_center) / (2.0 * half_width) - 0.5;
  intrinsics_.cy = height_ * top / (top - bottom) - 0.5;
  out.T_world_cam = camera_pose(glcam);
}

}  // namespace semsafe::render
