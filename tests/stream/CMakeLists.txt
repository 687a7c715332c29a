# The stream protocol's validator, the stream operator's waits, ages and replies over a real socket,
# and the Python client (src/python/semsafe/stream.py).
if(TARGET semsafe_stream)
  semsafe_gtest(stream_tests
    SOURCES protocol_test.cpp stream_operator_test.cpp
    DEPS semsafe_stream)
endif()

# The Python tests need python3-zmq and python3-pytest (Debian): the system interpreter has them
# where a python3 earlier on PATH (a pyenv, a venv) may not.
set(SEMSAFE_STREAM_PYTHON "" CACHE FILEPATH "python3 with zmq and pytest for the stream client tests")
if(NOT SEMSAFE_STREAM_PYTHON)
  foreach(candidate /usr/bin/python3 python3)
    execute_process(COMMAND ${candidate} -c "import zmq, pytest" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(SEMSAFE_STREAM_PYTHON ${candidate})
      break()
    endif()
  endforeach()
endif()
if(SEMSAFE_STREAM_PYTHON)
  add_test(NAME stream.python_client
           COMMAND ${SEMSAFE_STREAM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_stream_client.py)
  set_tests_properties(stream.python_client PROPERTIES TIMEOUT 60)
  # A simulated episode driven from another process, which is then killed (about 10 s).
  if(TARGET semsafe)
    add_test(NAME stream.episode_from_another_process
             COMMAND ${SEMSAFE_STREAM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_stream_episode.py)
    set_tests_properties(stream.episode_from_another_process PROPERTIES TIMEOUT 180
      ENVIRONMENT "SEMSAFE_BIN=$<TARGET_FILE:semsafe>;SEMSAFE_DATA_DIR=${PROJECT_SOURCE_DIR}")
  endif()
else()
  message(WARNING "tests/stream: no python3 with zmq and pytest (apt-get install python3-zmq python3-pytest): "
                  "the stream client's Python tests are not registered")
endif()
