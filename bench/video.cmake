# Episode video speed: wall time per written frame of `semsafe video` (render, overlay, encode).
if(TARGET semsafe_episode_video)
  semsafe_benchmark(bench_episode_video SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_episode_video.cpp
                    DEPS semsafe_episode_video)
endif()
