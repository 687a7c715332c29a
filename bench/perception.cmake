# bench_perception: fusing 100 frames of 640x480 RGB-D of a tabletop scene into the object map on one
# core (from decoded frames, and from the PNG files), and the superquadric envelope fit per object.
if(TARGET semsafe_perception_sim AND TARGET semsafe_render)
  semsafe_benchmark(bench_perception
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_perception.cpp
    DEPS semsafe_perception_sim semsafe_render)
endif()
