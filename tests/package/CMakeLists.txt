# The installed CMake package as a user meets it: install the build into a temporary prefix, move
# it (an install must be relocatable), run the installed CLI on installed data, and build and run
# tests/package/consumer/ (find_package(semsafe)) against it from outside the source tree.
# Needs the whole build (cmake --install installs every library and the CLI); 10-20 s here, most of
# it configuring the consumer (find_package(PCL) and VTK) and compiling its one file.
add_test(NAME package.install_and_consume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
          "${CMAKE_GENERATOR}" ${CMAKE_C_COMPILER} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(package.install_and_consume PROPERTIES LABELS package TIMEOUT 300)
