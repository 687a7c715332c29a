# The stream protocol's validator, the stream operator's waits, ages and replies over a real socket.
if(TARGET semsafe_stream)
  semsafe_gtest(stream_tests
    SOURCES protocol_test.cpp stream_operator_test.cpp
    DEPS semsafe_stream)
endif()
