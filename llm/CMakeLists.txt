# llm/: the semantic context format, LLM clients and constraint synthesis.
semsafe_library(semsafe_context
  SOURCES context/semantic_context.cpp context/relation_geometry.cpp
  DEPS semsafe_core nlohmann_json::nlohmann_json)

# The synthesis library (clients, offline reasoner, voting) is defined in synth/.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/synth/CMakeLists.txt)
  add_subdirectory(synth)
endif()
