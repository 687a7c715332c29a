#include "core/output_dir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

namespace semsafe::core {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarkerFormat = "semsafe-output-1";

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// The pid in a temporary's name (NAME.tmp.<pid>, NAME.partial-<pid>), or -1 for any other name.
long temporary_owner(const std::string& name) {
  static const std::regex kTemporary(R"(^.+\.(?:tmp\.|partial-)([0-9]{1,9})$)");
  std::smatch m;
  if (!std::regex_match(name, m, kTemporary)) return -1;
  return std::stol(m[1].str());
}

bool is_own_file(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == kOutputMarkerFile || name == kOutputLockFile;
}

// True when the folder holds nothing, or nothing but our own marker and lock files.
bool holds_only_own_files(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (!is_own_file(entry.path())) return false;
  return true;
}

nlohmann::json read_marker(const fs::path& file) {
  try {
    return nlohmann::json::parse(read_text_file(file.string()));
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

// Why a folder that is not empty cannot be claimed for (command, settings_id); "" when it can.
std::string refusal(const fs::path& dir, const std::string& command, const std::string& settings_id) {
  const fs::path marker = dir / kOutputMarkerFile;
  if (!fs::exists(marker))
    return "not empty and not made by semsafe (give a new or empty folder; nothing in it was changed)";
  const auto m = read_marker(marker);
  if (!m.is_object() || m.value("format", "") != kMarkerFormat || !m.contains("command") ||
      !m["command"].is_string() || !m.contains("settings") || !m["settings"].is_string())
    return std::string(kOutputMarkerFile) + " is damaged (give a new or empty folder)";
  const std::string made_by = m["command"].get<std::string>();
  if (made_by != command)
    return "made by `semsafe " + made_by + "`, not by `semsafe " + command + "` (give another folder)";
  if (m["settings"].get<std::string>() != settings_id)
    return "made by `semsafe " + command + "` with other settings (give another folder to keep both)";
  return "";
}

// Reads the pid the lock holder wrote into the lock file.
std::string holder_pid(int fd) {
  char buf[32] = {0};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  if (n <= 0) return "unknown";
  std::string s(buf, static_cast<size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s.empty() ? "unknown" : s;
}

}  // namespace

bool is_semsafe_entry(const std::string& name) {
  return name == kOutputMarkerFile || name == kOutputLockFile || temporary_owner(name) >= 0;
}

int remove_stale_temporaries(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return 0;
  int removed = 0;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = temporary_owner(name);
    if (pid < 0 || pid == ::getpid() || process_alive(pid)) continue;
    std::error_code rm;
    if (it->is_directory(rm)) {
      it.disable_recursion_pending();   // a dead run's staging folder: all of it is that run's
      removed += fs::remove_all(it->path(), rm) > 0 ? 1 : 0;
    } else {
      removed += fs::remove(it->path(), rm) ? 1 : 0;
    }
  }
  return removed;
}

OutputDir OutputDir::claim(const std::string& path, const std::string& command, const std::string& settings_id) {
  if (path.empty()) throw OutputClaimError("--out: empty path");
  const fs::path dir(path);
  std::error_code ec;
  OutputDir out;
  out.path_ = path;
  if (fs::exists(fs::symlink_status(dir, ec)) || fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw OutputClaimError(path + ": exists and is not a folder (nothing was changed)");
    if (!holds_only_own_files(dir)) {
      const std::string why = refusal(dir, command, settings_id);
      if (!why.empty()) throw OutputClaimError(path + ": " + why);
    }
  } else {
    make_directories(path);
    out.created_ = true;
  }

  const std::string lock_path = (dir / kOutputLockFile).string();
  out.lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (out.lock_fd_ < 0) throw OutputClaimError(lock_path + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(out.lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string pid = holder_pid(out.lock_fd_);
    ::close(out.lock_fd_);
    out.lock_fd_ = -1;
    out.created_ = false;   // the holder owns it now
    throw OutputClaimError(path + ": in use by another semsafe process (pid " + pid + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(out.lock_fd_, 0) != 0 || ::pwrite(out.lock_fd_, pid.data(), pid.size(), 0) < 0)
    throw OutputClaimError(lock_path + ": cannot write (" + std::strerror(errno) + ")");

  // Checked again under the lock: a process that held it may have marked the folder meanwhile.
  if (!holds_only_own_files(dir) || fs::exists(dir / kOutputMarkerFile)) {
    const std::string why = refusal(dir, command, settings_id);
    if (!why.empty()) throw OutputClaimError(path + ": " + why);
  }
  const nlohmann::json marker = {{"format", kMarkerFormat}, {"command", command}, {"settings", settings_id}};
  write_file_atomic((dir / kOutputMarkerFile).string(), marker.dump(1) + "\n");
  out.stale_removed_ = remove_stale_temporaries(path);
  return out;
}

OutputDir::OutputDir(OutputDir&& other) noexcept
    : path_(std::move(other.path_)), lock_fd_(other.lock_fd_), created_(other.created_),
      stale_removed_(other.stale_removed_) {
  other.lock_fd_ = -1;
  other.created_ = false;
}

OutputDir::~OutputDir() {
  if (lock_fd_ < 0) return;
  std::error_code ec;
  const fs::path dir(path_);
  if (fs::is_directory(dir, ec) && holds_only_own_files(dir)) {
    fs::remove(dir / kOutputMarkerFile, ec);
    fs::remove(dir / kOutputLockFile, ec);
    if (created_) fs::remove(dir, ec);
  }
  ::close(lock_fd_);
}

void check_output_file(const std::string& path, bool overwrite) {
  if (path.empty()) throw OutputClaimError("--out: empty path");
  std::error_code ec;
  const fs::path file(path);
  if (fs::is_directory(file, ec)) throw OutputClaimError(path + ": is a folder, not a file");
  if (fs::exists(file, ec) && !overwrite)
    throw OutputClaimError(path + ": exists (pass --overwrite to replace it; nothing was changed)");
  const fs::path parent = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const std::string prefix = file.filename().string() + ".tmp.";
  if (!fs::is_directory(parent, ec)) return;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = temporary_owner(name);
    if (pid > 0 && pid != ::getpid() && !process_alive(pid)) fs::remove(entry.path(), ec);
  }
}

}  // namespace semsafe::core
