# A program outside the semsafe source tree that uses the installed package, as a user's would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<semsafe prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
# C as well as C++: the PCL dependency (through VTK) finds MPI for C.
project(semsafe_consumer LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(semsafe 0.1 REQUIRED)

add_executable(semsafe_consumer main.cpp)
target_link_libraries(semsafe_consumer PRIVATE semsafe::runner)
