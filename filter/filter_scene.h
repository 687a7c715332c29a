// What one safety filter instance guards: the semantic envelopes (with their class-K functions),
// the environment-collision objects, the held object, the rotation weights and the robot base.
// Built from envelopes + semantic context by make_filter_scene() (semantic_adapter.h).
#pragma once

#include <Eigen/Geometry>

#include <vector>

#include "filter/barriers/environment_collision_barrier.h"
#include "filter/barriers/robot_spheres.h"
#include "filter/barriers/semantic_barrier.h"

namespace semsafe::filter {

struct FilterScene {
  std::vector<SemanticEnvelopeSpec> semantic;
  std::vector<CollisionObjectSpec> environment;
  HeldObject held;
  Eigen::Vector2d w_rot = Eigen::Vector2d::Zero();   // (w1, w2); zero = free rotation
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
};

}  // namespace semsafe::filter
