# The one command-line program, `semsafe`, with a subcommand per stage.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(semsafe ${cli_sources})
target_link_libraries(semsafe PRIVATE semsafe_core semsafe_sim semsafe_render semsafe_runner CLI11::CLI11 spdlog::spdlog)
