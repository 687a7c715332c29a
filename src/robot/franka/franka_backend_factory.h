// The one entry point make_backend() uses for backend "franka"; defined only in builds with
// libfranka (SEMSAFE_HAVE_LIBFRANKA), so that the rest of the project never includes libfranka.
#pragma once

#include <memory>

#include "robot/backend_config.h"

namespace semsafe::robot {

std::unique_ptr<RobotBackend> make_franka_backend(const BackendConfig& config);

}  // namespace semsafe::robot
