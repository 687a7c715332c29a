// Helpers for the HTTP tests: an OpenAI client configuration pointed at a local fake server, with
// short timeouts and backoff so that fault tests take milliseconds, and a scoped env variable.
#pragma once

#include <cstdlib>
#include <string>

#include "llm/synth/openai_client.h"
#include "llm/synth/testing/fake_openai_server.h"

namespace semsafe::llm::test {

inline OpenAiConfig local_config(const std::string& base_url) {
  OpenAiConfig c;
  c.base_url = base_url;
  c.model = "fake-model";
  c.api_key_env = "SEMSAFE_TEST_LLM_KEY_UNSET";
  c.connect_timeout_ms = 1000;
  c.request_timeout_ms = 5000;
  c.max_retries = 2;
  c.backoff_initial_ms = 5;
  c.backoff_max_ms = 20;
  c.concurrency = 16;
  return c;
}

inline std::string port_url(int port) { return "http://127.0.0.1:" + std::to_string(port) + "/v1"; }

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

// A made-up key: long and distinctive so that a grep for it cannot match by accident.
inline const std::string kFakeApiKey = "sk-semsafe-test-0d9f8e7c6b5a4f3e2d1c0b9a8f7e6d5c";

}  // namespace semsafe::llm::test
