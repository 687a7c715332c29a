# The one control loop (operator -> differential IK -> safety filter -> robot backend) with its
# observers; used by `semsafe run`, the benchmarks, the Python bindings and the hardware path.
semsafe_library(semsafe_loop
  SOURCES control_loop.cpp
  DEPS semsafe_filter semsafe_robot)
