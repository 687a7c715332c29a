// Output folders and files a command may write. Before a command writes, it claims its target:
// no command ever deletes or overwrites what it did not create, two processes never write one
// folder at once, and the temporaries of a killed run are cleaned up on the next one.
//
// A claimed folder carries two files of ours:
//   .semsafe-output.json  {"format": "semsafe-output-1", "command": ..., "settings": ...}: which
//                         command made the folder and with which settings (a hash), so that the
//                         same command with the same settings may resume or redo its work there;
//   .semsafe-output.lock  held with an exclusive flock(2) while the command runs; holds its pid.
#pragma once

#include <string>

#include "core/io.h"

namespace semsafe::core {

// A claim that was refused: the target belongs to the user, another command or another process.
struct OutputClaimError : IoError { using IoError::IoError; };

inline constexpr const char* kOutputMarkerFile = ".semsafe-output.json";
inline constexpr const char* kOutputLockFile = ".semsafe-output.lock";

class OutputDir {
 public:
  // Claims `path` for `command` ("render", "bench", ...) run with settings identified by
  // `settings_id` ("" where the command tracks its own settings inside the folder, as the
  // benchmark runner does per episode):
  //   - a missing or empty folder is created (as needed) and marked;
  //   - a folder marked by the same command and settings id is taken again (resume or redo);
  //   - a file, a non-empty folder without our marker, or one marked by another command or other
  //     settings is refused with OutputClaimError naming the path and the reason;
  //   - a folder another live process holds is refused, naming that process's pid.
  // Then removes the temporaries (*.tmp.<pid>, *.partial-<pid>) that dead processes left below it.
  static OutputDir claim(const std::string& path, const std::string& command, const std::string& settings_id);

  OutputDir(OutputDir&& other) noexcept;
  OutputDir& operator=(OutputDir&&) = delete;
  OutputDir(const OutputDir&) = delete;
  // Releases the lock. Where the folder holds nothing but our two files (the command failed
  // before writing), they are removed, and so is the folder if this claim created it: a failed
  // command leaves nothing behind.
  ~OutputDir();

  const std::string& path() const { return path_; }
  int stale_temporaries_removed() const { return stale_removed_; }

 private:
  OutputDir() = default;
  std::string path_;
  int lock_fd_ = -1;
  bool created_ = false;
  int stale_removed_ = 0;
};

// An output file a command is about to write (an MP4, a context JSON, a Markdown table): refuses an
// existing file unless `overwrite` (the user's explicit --overwrite), and a path that is a folder.
// Removes temporaries of this path that dead processes left (PATH.tmp.<pid>).
void check_output_file(const std::string& path, bool overwrite);

// Whether a file or folder name is one of ours: the output marker or lock, or a temporary named
// NAME.tmp.<pid> / NAME.partial-<pid> (of any process, live or dead).
bool is_semsafe_entry(const std::string& name);

// Removes the entries below `dir` (recursively, not following links) named like our temporaries,
// NAME.tmp.<pid> or NAME.partial-<pid>, whose process is gone; returns how many. Another live
// process's temporaries and every other file are left alone.
int remove_stale_temporaries(const std::string& dir);

}  // namespace semsafe::core
