#include "filter/barriers/barrier.h"

#include <algorithm>
#include <cmath>

namespace semsafe::filter {

int Barrier::add_group(const std::string& name) {
  group_names_.push_back(log_name(name));
  return num_groups() - 1;
}

int Barrier::find_or_add_group(const std::string& name) {
  const std::string full = log_name(name);
  const auto it = std::find(group_names_.begin(), group_names_.end(), full);
  if (it != group_names_.end()) return static_cast<int>(it - group_names_.begin());
  group_names_.push_back(full);
  return num_groups() - 1;
}

void Barrier::record(double* group_h, int local_group, double h) const {
  double& slot = group_h[group_offset_ + local_group];
  // NaN wins: a corrupted value must show up in the log rather than be hidden by a minimum.
  if (std::isnan(h) || h < slot) slot = h;
}

std::string Barrier::log_name(const std::string& name) const { return std::string("h_") + to_string(kind()) + "_" + name; }

}  // namespace semsafe::filter
