// Builds an episode's command source by name: "teleop" (scripted waypoints across the unsafe
// regions), "adversarial" (random dashes for invariance tests), "task:<name>" (scripted task
// policies, task_policies.h), "stream" (commands from another process over ZeroMQ,
// src/stream/stream_operator.h).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

#include "bench/runner/teleoperator.h"
#include "sim/scene.h"
#include "stream/stream_settings.h"

namespace semsafe::runner {

struct OperatorSpec {
  std::string kind = "teleop";
  TeleopSettings teleop;
  double adversarial_speed_m_s = 0.4;
  stream::StreamSettings stream;
};

// The operator for a scene, from the TCP's start position; throws robot::ConfigError naming the
// kind when it is unknown.
std::unique_ptr<loop::Operator> make_operator(const OperatorSpec& spec, const sim::SceneDescription& scene,
                                        const Eigen::Vector3d& tcp_start, std::uint64_t seed);

// The kinds make_operator accepts, for messages and --help.
std::string operator_kinds();

}  // namespace semsafe::runner
