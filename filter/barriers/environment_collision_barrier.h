// Environment-collision CBFs: every robot (and held-object) sphere against every part of every
// object, h = g_r(c) - 1 where g_r is the part's superquadric grown by the sphere radius r
// (inflate_for_clearance, precomputed per distinct radius). Far pairs are pruned before g is
// evaluated: whole bodies by their bounding balls, then sphere by sphere by bounding-sphere
// distance and by the part's oriented bounding box, each grown by the activation distance. link0 spheres never move and give no rows (their h is still
// monitored by evaluate()). Rows: h_env_<sphere>_<object>[_p<part>]; groups h_env_<body>_<object>.
#pragma once

#include <string>
#include <vector>

#include "filter/barriers/barrier.h"
#include "geometry/superquadric.h"

namespace semsafe::filter {

struct CollisionObjectSpec {
  std::string name;                          // scene object name, e.g. "books"
  std::vector<geometry::Superquadric> parts;   // environment envelope (one member per part)
  ClassK alpha;                              // with the caution weight already applied
};

class EnvironmentCollisionBarrier : public Barrier {
 public:
  // activation_distance_m: pairs whose sphere centre is farther than this beyond the grown
  // part's bounding box give no row. Throws std::invalid_argument for an invalid part.
  EnvironmentCollisionBarrier(std::vector<CollisionObjectSpec> objects, const RobotSpheres& spheres,
                              double activation_distance_m);

  BarrierKind kind() const override { return BarrierKind::kEnvironment; }
  int max_rows() const override { return static_cast<int>(pairs_.size()); }
  int append_rows(BarrierStep& step) const override;
  void evaluate(const Fr3Kinematics& kin, const RobotSpheres& spheres, double* group_h) const override;
  double row_value(int tag, const Fr3Kinematics& kin, const RobotSpheres& spheres) const override;

 private:
  struct Grown {                       // one part grown for one sphere radius
    geometry::Superquadric sq;
    double bound_radius;               // radius of the ball around sq.center that holds the box
  };
  struct Pair { int sphere, object, grown, group; std::string name; };
  struct Block { int body; Eigen::Vector3d part_center; double reach; int begin, end; };  // one body vs one part
  bool near(const Pair& p, const Eigen::Vector3d& c) const;
  std::vector<Block> blocks_;

  std::vector<CollisionObjectSpec> objects_;
  std::vector<Grown> grown_;
  std::vector<Pair> pairs_;
  double activation_;
};

}  // namespace semsafe::filter
