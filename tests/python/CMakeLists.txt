# The Python bindings' tests (pytest, Debian's python3-pytest), run against the package assembled
# in the build tree (PYTHONPATH=build/python) with the repository's data.
if(NOT TARGET semsafe_python)
  return()
endif()
add_test(NAME python_bindings
  COMMAND ${SEMSAFE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(python_bindings PROPERTIES
  ENVIRONMENT "PYTHONPATH=${SEMSAFE_PYTHON_DIR};SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR};SEMSAFE_CLI=$<TARGET_FILE:semsafe>"
  LABELS python TIMEOUT 300)
