# Finds every third-party dependency; all of them are Debian 12 packages (scripts/install_deps.sh).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CURL REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Ceres REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io filters kdtree segmentation sample_consensus)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# MuJoCo 2.2.2 (libmujoco-dev) ships no CMake config: find header and library directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(mujoco::mujoco UNKNOWN IMPORTED)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")

# Debian builds cpp-httplib as a shared library with a pkg-config file (no CMake config).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(httplib::httplib ALIAS PkgConfig::CPP_HTTPLIB)

if(SEMSAFE_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SEMSAFE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
