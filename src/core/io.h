// File helpers every stage shares: whole-file reads with a clear error, and atomic writes so that
// an interrupted run never leaves a half-written result behind.
#pragma once

#include <stdexcept>
#include <string>

namespace semsafe::core {

// One-line message naming the file and the problem.
struct IoError : std::runtime_error { using std::runtime_error::runtime_error; };

// Reads a whole file; throws IoError("PATH: cannot open (No such file or directory)").
std::string read_text_file(const std::string& path);

// Writes to PATH.tmp.<pid> in the same directory, flushes, then renames over PATH (atomic on POSIX).
// Creates missing parent directories. Throws IoError on failure and removes the temporary file.
void write_file_atomic(const std::string& path, const std::string& contents);

// Creates a directory and its parents; throws IoError naming the path on failure.
void make_directories(const std::string& path);

}  // namespace semsafe::core
