# Small helpers so that each area's CMakeLists.txt stays a list of its own targets.
include(GNUInstallDirs)

# semsafe_library(NAME SOURCES ... DEPS ...): a static library whose headers are included as
# "area/file.h" relative to src/ or to the repository root (include/semsafe/ once installed).
# Every one is part of the installed package as semsafe::<NAME without semsafe_> (also an alias in
# the build tree); cmake/SemsafeInstall.cmake installs and exports them all.
function(semsafe_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/semsafe>)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  string(REGEX REPLACE "^semsafe_" "" export_name ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
  add_library(semsafe::${export_name} ALIAS ${name})
  set_property(GLOBAL APPEND PROPERTY SEMSAFE_PACKAGE_LIBRARIES ${name})
endfunction()

# semsafe_gtest(NAME SOURCES ... DEPS ... [TIMEOUT s] [LABELS ...]): one GoogleTest executable,
# each TEST registered with ctest. Tests find models/ and scenes/ through SEMSAFE_DATA_DIR.
function(semsafe_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# semsafe_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark program in bench/.
function(semsafe_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
endfunction()

# Adds every immediate subdirectory of the current source dir that has a CMakeLists.txt.
function(semsafe_add_subdirectories)
  file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(d ${children})
    if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
      add_subdirectory(${d})
    endif()
  endforeach()
endfunction()
