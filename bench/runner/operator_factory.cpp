#include "bench/runner/operator_factory.h"

#include "bench/runner/task_policies.h"
#include "robot/backend_config.h"
#include "stream/stream_operator.h"

namespace semsafe::runner {

namespace {
constexpr const char kTaskPrefix[] = "task:";
}

std::string operator_kinds() { return "teleop, adversarial, stream, task:<name> with <name> one of " + task_names(); }

std::unique_ptr<loop::Operator> make_operator(const OperatorSpec& spec, const sim::SceneDescription& scene,
                                        const Eigen::Vector3d& tcp_start, std::uint64_t seed) {
  if (spec.kind == "teleop")
    return std::make_unique<ScriptedTeleoperator>(crossing_waypoints(scene, tcp_start, seed), spec.teleop, seed);
  if (spec.kind == "adversarial")
    return std::make_unique<AdversarialOperator>(scene, spec.adversarial_speed_m_s, 1.0, seed);
  if (spec.kind == "stream") return std::make_unique<stream::StreamOperator>(spec.stream);
  if (spec.kind.rfind(kTaskPrefix, 0) == 0)
    return std::make_unique<TaskPolicy>(make_task_plan(spec.kind.substr(sizeof kTaskPrefix - 1), scene, tcp_start),
                                        spec.teleop, seed);
  throw robot::ConfigError("unknown operator '" + spec.kind + "' (" + operator_kinds() + ")");
}

}  // namespace semsafe::runner
