#include "bench/runner/operator_factory.h"

#include "robot/backend_config.h"

namespace semsafe::runner {

std::string operator_kinds() { return "teleop, adversarial"; }

std::unique_ptr<Operator> make_operator(const OperatorSpec& spec, const sim::SceneDescription& scene,
                                        const Eigen::Vector3d& tcp_start, std::uint64_t seed) {
  if (spec.kind == "teleop")
    return std::make_unique<ScriptedTeleoperator>(crossing_waypoints(scene, tcp_start, seed), spec.teleop, seed);
  if (spec.kind == "adversarial")
    return std::make_unique<AdversarialOperator>(scene, spec.adversarial_speed_m_s, 1.0, seed);
  throw robot::ConfigError("unknown operator '" + spec.kind + "' (" + operator_kinds() + ")");
}

}  // namespace semsafe::runner
