# The real-FR3 backend. Its settings (collision thresholds, load, gripper) parse without libfranka
# and are always built; the backend itself only when libfranka is found. SEMSAFE_WITH_FRANKA:
# AUTO (default: build it if found), ON (require libfranka), OFF (never).
set(SEMSAFE_WITH_FRANKA AUTO CACHE STRING "Build the real-FR3 backend: AUTO, ON or OFF")
set_property(CACHE SEMSAFE_WITH_FRANKA PROPERTY STRINGS AUTO ON OFF)

semsafe_library(semsafe_franka_settings
  SOURCES franka_settings.cpp
  DEPS nlohmann_json::nlohmann_json)

# The backend configuration (semsafe_robot) reads the "realtime" and "franka" objects and wraps the
# MuJoCo backend in the real-time layer on request.
target_link_libraries(semsafe_robot PUBLIC semsafe_realtime semsafe_franka_settings)

if(NOT SEMSAFE_WITH_FRANKA STREQUAL "OFF")
  if(SEMSAFE_WITH_FRANKA STREQUAL "ON")
    find_package(Franka REQUIRED)
  else()
    find_package(Franka QUIET)
  endif()
endif()

if(Franka_FOUND)
  message(STATUS "semsafe: real-FR3 backend ON (libfranka ${Franka_VERSION} at ${Franka_DIR})")
  semsafe_library(semsafe_franka
    SOURCES franka_control.cpp franka_backend.cpp
    DEPS semsafe_realtime semsafe_franka_settings Franka::Franka spdlog::spdlog)
  target_link_libraries(semsafe_robot PUBLIC semsafe_franka)
  target_compile_definitions(semsafe_robot PRIVATE SEMSAFE_HAVE_LIBFRANKA)
else()
  message(STATUS "semsafe: real-FR3 backend OFF (SEMSAFE_WITH_FRANKA=${SEMSAFE_WITH_FRANKA}; libfranka not found or "
                 "disabled; set -DFranka_DIR=<prefix>/lib/cmake/Franka to build it); 'backend: franka' will be refused")
endif()
