#include "core/data_dir.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

// Both set by src/CMakeLists.txt; the fallbacks keep a stray compile of this file working.
#ifndef SEMSAFE_SOURCE_DATA_DIR
#define SEMSAFE_SOURCE_DATA_DIR "."
#endif
#ifndef SEMSAFE_INSTALL_DATA_DIR
#define SEMSAFE_INSTALL_DATA_DIR ""
#endif

namespace semsafe::core {
namespace fs = std::filesystem;

namespace {

bool holds_scenes(const fs::path& dir) {
  std::error_code ec;
  return !dir.empty() && fs::is_directory(dir / "scenes", ec);
}

// PREFIX/share/semsafe for a program at PREFIX/bin/NAME; empty when the program's path is unknown.
fs::path beside_program() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return exe.parent_path().parent_path() / "share" / "semsafe";
}

}  // namespace

DataDir locate_data_dir() {
  if (const char* env = std::getenv("SEMSAFE_DATA_DIR"); env && *env) return {env, "SEMSAFE_DATA_DIR"};
  if (const fs::path p = beside_program(); holds_scenes(p)) return {p.string(), "installed beside the program"};
  if (holds_scenes(SEMSAFE_SOURCE_DATA_DIR)) return {SEMSAFE_SOURCE_DATA_DIR, "source tree"};
  if (holds_scenes(SEMSAFE_INSTALL_DATA_DIR)) return {SEMSAFE_INSTALL_DATA_DIR, "install prefix"};
  return {SEMSAFE_SOURCE_DATA_DIR, "source tree (no scenes/ found anywhere)"};
}

std::string data_dir() { return locate_data_dir().path; }

}  // namespace semsafe::core
