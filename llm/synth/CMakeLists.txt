# llm/synth: semantic constraint synthesis (prompting, voting, OpenAI-compatible client, response
# cache, offline common-sense reasoner, evaluation). Library semsafe_llm.

# The knowledge base is compiled in, so the offline backend needs no data directory at run time.
set(semsafe_kb_json ${PROJECT_SOURCE_DIR}/llm/data/knowledge_base.json)
file(READ ${semsafe_kb_json} SEMSAFE_KB_JSON)
configure_file(embedded_knowledge_base.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_knowledge_base.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${semsafe_kb_json})

semsafe_library(semsafe_llm
  SOURCES
    sha256.cpp
    query.cpp
    prompt_builder.cpp
    answer_schema.cpp
    voting.cpp
    openai_client.cpp
    response_cache.cpp
    knowledge_base.cpp
    offline_reasoner.cpp
    synthesizer.cpp
    llm_config.cpp
    evaluation.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_knowledge_base.cpp
  DEPS semsafe_context semsafe_core nlohmann_json::nlohmann_json CURL::libcurl spdlog::spdlog Threads::Threads)
target_compile_definitions(semsafe_llm PRIVATE SEMSAFE_SOURCE_DATA_DIR="${SEMSAFE_SOURCE_DATA_DIR}")

# An OpenAI-compatible chat-completions server on 127.0.0.1 with scripted answers and faults, for
# the tests and the benchmark (never for production use).
semsafe_library(semsafe_llm_fake_server
  SOURCES testing/fake_openai_server.cpp
  DEPS semsafe_llm httplib::httplib nlohmann_json::nlohmann_json Threads::Threads)

# `semsafe synth`, `eval-synth` and `bench table1` live in src/cli/cmd_llm.cpp, which the CLI
# compiles with all of src/cli/*.cpp; link this library into the CLI once src/cli has defined it
# (deferred to the end of the top-level directory, which adds src/cli after llm/).
function(semsafe_link_llm_into_cli)
  if(TARGET semsafe AND EXISTS ${PROJECT_SOURCE_DIR}/src/cli/cmd_llm.cpp)
    target_link_libraries(semsafe PRIVATE semsafe_llm)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL semsafe_link_llm_into_cli)
