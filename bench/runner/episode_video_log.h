// The parts of a logged episode that its video replays: the arm pose, filter status, barrier
// minima and ground-truth verdict of each step of DIR/steps.jsonl (see episode.h for the format).
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace semsafe::runner::video {

enum BarrierKind { kSem, kEnv, kSelf, kLim, kNumKinds };
const char* kind_prefix(BarrierKind kind);   // "h_sem_", ...

// The smallest barrier of one kind in a step; NaN when some barrier of the kind could not be
// evaluated (logged as null), which the video shows as violated.
struct KindMinimum {
  bool present = false;
  double h = std::numeric_limits<double>::infinity();
  std::string name;                           // without the prefix, e.g. "laptop_above"
};

struct LoggedStep {
  double t_s = 0.0;
  std::array<double, 7> q{};                  // joint angles, rad
  std::string status;                         // filter status; empty without a filter
  std::vector<std::string> violates;          // ground-truth kinds violated ("sem", "env", ...)
  std::array<KindMinimum, kNumKinds> minimum;
  std::vector<double> h_envelope;             // per requested semantic group (NaN: not evaluable or absent)
  std::vector<bool> envelope_logged;          // whether the group appeared in the step at all
};

// Reads every step; envelope_groups are the "h_sem_<envelope>" keys whose values are wanted per
// step, in this order. Throws VideoError "PATH: cannot open ..." / "PATH:LINE: <problem>" /
// "PATH: no steps".
std::vector<LoggedStep> read_logged_steps(const std::string& path, const std::vector<std::string>& envelope_groups);

}  // namespace semsafe::runner::video
