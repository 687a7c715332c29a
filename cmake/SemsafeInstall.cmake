# `cmake --install build --prefix P` makes P a CMake package that find_package(semsafe) finds:
#   P/lib/libsemsafe_*.a, exported as semsafe::<name> (every semsafe_library, whichever area adds it)
#   P/include/semsafe/{core,sim,...,filter,llm,bench}/*.h (the include paths the code uses)
#   P/bin/semsafe and P/share/semsafe/{models,scenes,llm/data,bench/configs,bench/plots}, found by the
#     installed programs without SEMSAFE_DATA_DIR (core/data_dir.h)
#   P/lib/cmake/semsafe/semsafeConfig.cmake (+ version file, exported targets)
# Included at the end of the top-level CMakeLists.txt, when every library exists. The config finds
# the third-party packages the exported libraries link, derived from their link interfaces, so
# that a library added later with a known dependency needs no edit here.
include(CMakePackageConfigHelpers)

set(SEMSAFE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/semsafe)
set(SEMSAFE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/semsafe)

# The package (one key of semsafe_dependency_code) that provides a link item; "" for an item that
# needs none (a flag, a path, a generator expression for the build tree only, a scope marker). Unknown names leave
# out_var unset.
function(semsafe_dependency_of item out_var)
  set(rules
    "^Threads::" Threads
    "^Eigen3::" Eigen3
    "^nlohmann_json::" nlohmann_json
    "^spdlog::" spdlog
    "^CLI11::" CLI11
    "^CURL::" CURL
    "^opencv_" OpenCV
    "^Ceres::" Ceres
    "^(pcl_|Boost::|VTK::|FLANN::|libusb::)" PCL
    "^PkgConfig::OSMESA$" osmesa
    "^(httplib::httplib|PkgConfig::CPP_HTTPLIB)$" httplib
    "^mujoco::mujoco$" mujoco
    "^Franka::" Franka
    "^(cppzmq|cppzmq-static|libzmq|libzmq-static)$" cppzmq
    "^pybind11::" pybind11
    "^Python3::" Python3)
  # ::@(dir) ... ::@ bracket the items that another directory's target_link_libraries added.
  if(item MATCHES "^(-|/|::@|\\$<BUILD_INTERFACE:)" OR item STREQUAL "")
    set(${out_var} "" PARENT_SCOPE)
    return()
  endif()
  list(LENGTH rules n)
  math(EXPR last "${n} - 1")
  foreach(i RANGE 0 ${last} 2)
    math(EXPR j "${i} + 1")
    list(GET rules ${i} pattern)
    list(GET rules ${j} package)
    if(item MATCHES "${pattern}")
      set(${out_var} ${package} PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

# The config-file lines that make the imported targets of one package; each leaves the config
# with semsafe_FOUND FALSE and a message naming the missing package (and its Debian name).
function(semsafe_dependency_code package out_var)
  set(find_mujoco [=[
if(NOT TARGET mujoco::mujoco)
  find_path(SEMSAFE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(SEMSAFE_MUJOCO_LIBRARY NAMES mujoco)
  if(NOT SEMSAFE_MUJOCO_INCLUDE_DIR OR NOT SEMSAFE_MUJOCO_LIBRARY)
    set(semsafe_FOUND FALSE)
    set(semsafe_NOT_FOUND_MESSAGE "semsafe needs MuJoCo (mujoco/mujoco.h and libmujoco; Debian: libmujoco-dev)")
    return()
  endif()
  add_library(mujoco::mujoco UNKNOWN IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES
    IMPORTED_LOCATION "${SEMSAFE_MUJOCO_LIBRARY}" INTERFACE_INCLUDE_DIRECTORIES "${SEMSAFE_MUJOCO_INCLUDE_DIR}")
endif()
]=])
  set(find_pkgconfig [=[
if(NOT TARGET PkgConfig::@VAR@)
  find_dependency(PkgConfig)
  pkg_check_modules(@VAR@ QUIET IMPORTED_TARGET @MODULE@)
  if(NOT @VAR@_FOUND)
    set(semsafe_FOUND FALSE)
    set(semsafe_NOT_FOUND_MESSAGE "semsafe needs the pkg-config module @MODULE@ (Debian: @DEBIAN@)")
    return()
  endif()
endif()
]=])
  if(package STREQUAL "mujoco")
    set(code "${find_mujoco}")
  elseif(package STREQUAL "osmesa")
    string(REPLACE "@VAR@" OSMESA code "${find_pkgconfig}")
    string(REPLACE "@MODULE@" osmesa code "${code}")
    string(REPLACE "@DEBIAN@" libosmesa6-dev code "${code}")
  elseif(package STREQUAL "httplib")
    string(REPLACE "@VAR@" CPP_HTTPLIB code "${find_pkgconfig}")
    string(REPLACE "@MODULE@" cpp-httplib code "${code}")
    string(REPLACE "@DEBIAN@" libcpp-httplib-dev code "${code}")
    string(APPEND code "if(NOT TARGET httplib::httplib)\n  add_library(httplib::httplib ALIAS PkgConfig::CPP_HTTPLIB)\nendif()\n")
  elseif(package STREQUAL "Eigen3")
    set(code "find_dependency(Eigen3 3.4 NO_MODULE)\n")
  elseif(package STREQUAL "nlohmann_json")
    set(code "find_dependency(nlohmann_json 3.10)\n")
  elseif(package STREQUAL "OpenCV")
    set(code "find_dependency(OpenCV COMPONENTS core imgproc imgcodecs videoio)\n")
  elseif(package STREQUAL "PCL")
    # Debian's PCL brings VTK, whose VTK::mpi needs MPI for C: without C the consumer's generate
    # step fails on "MPI::MPI_C not found", far from the cause.
    set(code [=[
get_property(semsafe_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
if(NOT "C" IN_LIST semsafe_languages)
  set(semsafe_FOUND FALSE)
  set(semsafe_NOT_FOUND_MESSAGE "semsafe needs the C language enabled, project(... LANGUAGES C CXX): its PCL dependency brings VTK, which finds MPI for C")
  return()
endif()
find_dependency(PCL COMPONENTS common io filters kdtree segmentation sample_consensus)
]=])
  elseif(package STREQUAL "Python3")
    set(code "find_dependency(Python3 COMPONENTS Interpreter Development)\n")
  else()
    set(code "find_dependency(${package})\n")
  endif()
  set(${out_var} "${code}" PARENT_SCOPE)
endfunction()

# The libraries of the package: every semsafe_library outside tests/ whose link interface the
# config can reproduce. A library that links something unknown (or an in-tree target that is not
# a semsafe_library) is left out with a warning rather than breaking the build; so is every
# library that depends on it.
get_property(semsafe_candidates GLOBAL PROPERTY SEMSAFE_PACKAGE_LIBRARIES)
set(semsafe_exported "")
foreach(lib ${semsafe_candidates})
  get_target_property(dir ${lib} SOURCE_DIR)
  string(FIND "${dir}/" "${PROJECT_SOURCE_DIR}/tests/" at)
  if(NOT at EQUAL 0)
    list(APPEND semsafe_exported ${lib})
  endif()
endforeach()

set(semsafe_packages "")
set(semsafe_changed TRUE)
while(semsafe_changed)
  set(semsafe_changed FALSE)
  set(semsafe_packages "")
  foreach(lib ${semsafe_exported})
    get_target_property(items ${lib} INTERFACE_LINK_LIBRARIES)
    if(NOT items)
      set(items "")
    endif()
    set(problem "")
    foreach(item ${items})
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
      if(TARGET ${item})
        get_target_property(aliased ${item} ALIASED_TARGET)
        if(aliased)
          set(item ${aliased})
        endif()
        get_target_property(imported ${item} IMPORTED)
        if(NOT imported)
          if(NOT item IN_LIST semsafe_exported)
            set(problem "links the in-tree target ${item}, which is not part of the package")
          endif()
          continue()
        endif()
      endif()
      unset(package)
      semsafe_dependency_of("${item}" package)
      if(NOT DEFINED package)
        set(problem "links '${item}', which semsafeConfig.cmake does not know how to find (add it to semsafe_dependency_of in cmake/SemsafeInstall.cmake)")
      elseif(NOT package STREQUAL "")
        list(APPEND semsafe_packages ${package})
      endif()
    endforeach()
    if(problem)
      message(WARNING "semsafe package: ${lib} ${problem}; it is left out of the installed package")
      list(REMOVE_ITEM semsafe_exported ${lib})
      set(semsafe_changed TRUE)
      break()
    endif()
  endforeach()
endwhile()
list(REMOVE_DUPLICATES semsafe_packages)

# In a fixed order (Threads and Eigen before the packages that use them), only those needed.
set(SEMSAFE_FIND_DEPENDENCIES "")
foreach(package Threads Eigen3 nlohmann_json spdlog CLI11 CURL OpenCV Ceres PCL osmesa httplib mujoco Franka cppzmq
                Python3 pybind11)
  if(package IN_LIST semsafe_packages)
    semsafe_dependency_code(${package} code)
    string(APPEND SEMSAFE_FIND_DEPENDENCIES "${code}")
  endif()
endforeach()
string(REPLACE ";" " " semsafe_exported_text "${semsafe_exported}")
message(STATUS "semsafe package: ${semsafe_exported_text}")

install(TARGETS ${semsafe_exported} EXPORT semsafeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT semsafeTargets NAMESPACE semsafe:: DESTINATION ${SEMSAFE_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/semsafeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/semsafeConfig.cmake
  INSTALL_DESTINATION ${SEMSAFE_INSTALL_CMAKEDIR}
  PATH_VARS SEMSAFE_INSTALL_DATADIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/semsafeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/semsafeConfig.cmake ${PROJECT_BINARY_DIR}/semsafeConfigVersion.cmake
  DESTINATION ${SEMSAFE_INSTALL_CMAKEDIR})

# Public headers, at the paths the code includes them by. The CLI's and the Python module's are
# internal to those programs.
foreach(root src filter llm bench)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/${root} ${PROJECT_SOURCE_DIR}/${root}/*.h)
  foreach(h ${headers})
    if(root STREQUAL "src" AND h MATCHES "^(cli|python)/")
      continue()
    endif()
    get_filename_component(sub ${h} DIRECTORY)
    if(root STREQUAL "src")
      set(dest ${CMAKE_INSTALL_INCLUDEDIR}/semsafe/${sub})
    else()
      set(dest ${CMAKE_INSTALL_INCLUDEDIR}/semsafe/${root}/${sub})
    endif()
    install(FILES ${PROJECT_SOURCE_DIR}/${root}/${h} DESTINATION ${dest})
  endforeach()
endforeach()

if(TARGET semsafe)
  install(TARGETS semsafe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/scenes DESTINATION ${SEMSAFE_INSTALL_DATADIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/llm/data DESTINATION ${SEMSAFE_INSTALL_DATADIR}/llm)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/configs ${PROJECT_SOURCE_DIR}/bench/plots
  DESTINATION ${SEMSAFE_INSTALL_DATADIR}/bench)
