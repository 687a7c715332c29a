// Generates the MJCF of a scene (objects as static bodies, lights, camera settings) that includes
// the FR3 model, and the held-object fragment included at the TCP.
#pragma once

#include <string>

#include "sim/held_object.h"
#include "sim/scene.h"

namespace semsafe::sim {

struct MjcfOptions {
  int offscreen_width = 1280;
  int offscreen_height = 960;
};

std::string scene_mjcf(const SceneDescription& scene, const MjcfOptions& options);
std::string held_object_mjcf(const HeldObject& held);

// Body name of a scene object in the generated model ("obj_<name>").
std::string object_body_name(const std::string& object_name);

}  // namespace semsafe::sim
