// Helpers shared by the llm tests: temporary directories, reading every file under a directory,
// capturing spdlog output, and locating the repository's data files.
#pragma once

#include <dirent.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/io.h"

namespace semsafe::llm::test {

inline std::string make_temp_dir() {
  std::string templ = "/tmp/semsafe_llm_test_XXXXXX";
  if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  return templ;
}

// Concatenated contents of every regular file below dir (recursively), each preceded by its path.
inline std::string read_tree(const std::string& dir) {
  std::string all;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return all;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = dir + "/" + name;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) continue;
    if (S_ISDIR(st.st_mode))
      all += read_tree(path);
    else
      all += path + "\n" + core::read_text_file(path) + "\n";
  }
  ::closedir(d);
  return all;
}

inline int count_files(const std::string& dir) {
  int n = 0;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = dir + "/" + name;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) continue;
    n += S_ISDIR(st.st_mode) ? count_files(path) : 1;
  }
  ::closedir(d);
  return n;
}

// Routes the default spdlog logger into a string at trace level for the capture's lifetime.
class LogCapture {
 public:
  LogCapture() : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(stream_);
    auto logger = std::make_shared<spdlog::logger>("capture", sink);
    logger->set_level(spdlog::level::trace);
    spdlog::set_default_logger(logger);
  }
  ~LogCapture() { spdlog::set_default_logger(previous_); }
  std::string text() const { return stream_.str(); }

 private:
  std::ostringstream stream_;
  std::shared_ptr<spdlog::logger> previous_;
};

inline std::string repo_file(const std::string& relative) {
  const char* d = std::getenv("SEMSAFE_DATA_DIR");
  return std::string(d ? d : ".") + "/" + relative;
}

}  // namespace semsafe::llm::test
