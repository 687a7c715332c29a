// Common interface of the barrier classes (mink-style): each kind of CBF appends its rows
// a'u >= b (a = dh/dq, b = -alpha(h)) to the preallocated ConstraintRows of one filter step, and
// reports the smallest h of each of its named groups (the log's h_<kind>_<name> columns).
#pragma once

#include <string>
#include <vector>

#include "filter/barriers/class_k.h"
#include "filter/barriers/constraint_rows.h"
#include "filter/barriers/robot_spheres.h"
#include "filter/kinematics/fr3_kinematics.h"

namespace semsafe::filter {

struct BarrierStep {
  const Fr3Kinematics& kin;
  const RobotSpheres& spheres;
  ConstraintRows& rows;
  double* group_h;   // all groups of the filter, pre-filled with +inf (= nothing evaluated: far)
};

class Barrier {
 public:
  virtual ~Barrier() = default;
  virtual BarrierKind kind() const = 0;
  // Upper bound on the rows offered per step (for preallocation).
  virtual int max_rows() const = 0;
  // Appends this step's rows after pruning; returns how many were kept (0: inactive this step).
  virtual int append_rows(BarrierStep& step) const = 0;
  // Exact smallest h of every group at the state of kin/spheres, without pruning (monitoring and
  // tests). Writes group_h[group_offset() + k] for each of its groups k.
  virtual void evaluate(const Fr3Kinematics& kin, const RobotSpheres& spheres, double* group_h) const = 0;
  // h of one of its rows (RowInfo::tag) at another state, e.g. the predicted next one. Allocation-free.
  virtual double row_value(int tag, const Fr3Kinematics& kin, const RobotSpheres& spheres) const = 0;

  const std::vector<std::string>& group_names() const { return group_names_; }
  int num_groups() const { return static_cast<int>(group_names_.size()); }
  void set_group_offset(int offset) { group_offset_ = offset; }
  int group_offset() const { return group_offset_; }
  void set_index(int index) { index_ = index; }   // position in the filter's barrier list

 protected:
  int add_group(const std::string& name);   // returns the local group index
  int find_or_add_group(const std::string& name);
  void record(double* group_h, int local_group, double h) const;
  std::string log_name(const std::string& name) const;   // "h_<kind>_<name>"
  RowInfo row_info(const std::string* name, int local_group, double h, int tag) const {
    return RowInfo{kind(), name, group_offset_ + local_group, h, index_, tag};
  }

 private:
  std::vector<std::string> group_names_;
  int group_offset_ = 0;
  int index_ = -1;
};

}  // namespace semsafe::filter
