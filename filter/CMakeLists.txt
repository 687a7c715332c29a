# filter/: the dense QP solver, the barrier library and the CBF-QP safety filter.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/qp/CMakeLists.txt)
  add_subdirectory(qp)
endif()
