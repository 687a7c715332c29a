# src/python: the pybind11 module _semsafe and the package semsafe around it, assembled in
# build/python/semsafe so that PYTHONPATH=build/python imports it from the build tree.
# Debian's pybind11-dev, python3-dev and python3-numpy (scripts/install_deps.sh).

# Debian's numpy and pytest are installed for /usr/bin/python3; a pyenv or venv interpreter
# earlier in PATH has neither, so that one is preferred unless the caller names another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings and their tests")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(_semsafe MODULE
  bindings/module.cpp bindings/convert.cpp bindings/filter_bindings.cpp bindings/sim_bindings.cpp)
target_link_libraries(_semsafe PRIVATE semsafe_sessions)
set(SEMSAFE_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the built package")
# FindPython3's variables are this directory's; the tests (tests/python) run the same interpreter.
set(SEMSAFE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
set_target_properties(_semsafe PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SEMSAFE_PYTHON_DIR}/semsafe)

# The package's Python files, copied next to the module whenever one changes.
file(GLOB semsafe_py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/semsafe/*.py)
set(semsafe_py_outputs)
foreach(src ${semsafe_py_sources})
  get_filename_component(name ${src} NAME)
  set(out ${SEMSAFE_PYTHON_DIR}/semsafe/${name})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${out} DEPENDS ${src}
                     COMMENT "semsafe package: ${name}")
  list(APPEND semsafe_py_outputs ${out})
endforeach()
add_custom_target(semsafe_python ALL DEPENDS ${semsafe_py_outputs} _semsafe)
