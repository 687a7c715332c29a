// The constraint rows a'u >= b that the barriers append each filter step, with the bookkeeping the
// log needs (kind, row and group names, h). Preallocated: append() never allocates, and a row that
// cannot bind inside the joint velocity box is counted but not kept (it would not change the QP).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace semsafe::filter {

using RowVector7d = Eigen::Matrix<double, 1, 7>;

enum class BarrierKind : std::uint8_t { kSemantic, kEnvironment, kSelf, kLimit };
inline constexpr int kNumBarrierKinds = 4;
const char* to_string(BarrierKind k);   // "sem", "env", "self", "lim"

struct RowInfo {
  BarrierKind kind;
  const std::string* name;   // full log name, e.g. "h_env_link5s2_books_p0"; owned by the barrier
  int group;                 // index into the filter's groups (e.g. "h_env_link5_books")
  double h;                  // barrier value at the current state
  int barrier;               // index of the barrier that made the row (in the filter's list)
  int tag;                   // the barrier's own index of the row, for Barrier::row_value
};

class ConstraintRows {
 public:
  void reserve(int capacity);
  // Starts a step: forgets the rows, sets the velocity box used for the redundancy test.
  void begin(const Eigen::Matrix<double, 7, 1>& u_min, const Eigen::Matrix<double, 7, 1>& u_max);

  // Appends a u >= b. Returns false when the row is redundant (min of a u over the box >= b) and
  // was dropped. Throws std::length_error beyond the reserved capacity (a sizing bug: a row must
  // never be dropped silently).
  bool append(const RowVector7d& a, double b, const RowInfo& info);

  int size() const { return count_; }
  int capacity() const { return static_cast<int>(b_.size()); }
  int candidates() const { return candidates_; }   // rows offered this step, kept or not
  const RowVector7d row(int i) const { return A_.row(i); }
  double rhs(int i) const { return b_[i]; }
  const RowInfo& info(int i) const { return info_[i]; }

 private:
  Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor> A_;
  Eigen::VectorXd b_;
  std::vector<RowInfo> info_;
  Eigen::Matrix<double, 7, 1> u_min_ = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 7, 1> u_max_ = Eigen::Matrix<double, 7, 1>::Zero();
  int count_ = 0;
  int candidates_ = 0;
};

}  // namespace semsafe::filter
