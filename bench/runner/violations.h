// Ground-truth violation counting for the benchmark (Table II): whether a robot state violates
// C_sem, C_env, C_self or C_lim judged against the scene's true primitives and the true semantic
// context, never against the filter's fitted envelopes.
//
// True unsafe regions, per part of an object (P the part's solid, [lo, hi] its extent along an
// axis, F_z its footprint = projection onto the xy plane, F_x / F_y its projections onto yz / xz,
// W the workspace box, z_s the support top below the object); the definitions follow
// envelopes/spatial_relations.h, evaluated on the true solids with no fit margin:
//   above        x.xy in F_z and x.z >= lo_z            (the part and the column over it, to W's top)
//   below        x.xy in F_z and x.z <= hi_z
//   under        x.xy in F_z and z_s <= x.z <= hi_z
//   on_top_of    x.xy in F_z and hi_z <= x.z <= hi_z + on_top_of_height
//   around       dist(x.xy, F_z) <= around_radius and lo_z <= x.z <= hi_z + around_radius
//   next_to      dist(x.xy, F_z) <= next_to_radius and lo_z <= x.z <= hi_z
//   near         dist(x, P) <= near_radius
//   left_of      x.xz in F_y and x.y <= hi_y  (swept along -y); right_of: x.y >= lo_y
//   in_front_of  x.yz in F_x and x.x <= hi_x  (swept along -x); behind:   x.x >= lo_x
//   inside       x in the axis-aligned bounding box of all parts
// A point violates a region only if it is inside by more than the tolerance (every bound shrunk
// by it). The sweeps' "x.y <= hi_y" bound is a superset of the exact sweep of a tilted part (the
// conservative side); the scenes' parts are upright, where it is exact.
// The points checked for C_sem are the TCP and the held object's true surface samples.
// C_env: a robot collision sphere (fr3::kCollisionSpheres) or a held-object surface sample
// penetrating a true scene primitive by more than the tolerance. C_self: a pair of spheres on
// non-excluded bodies overlapping by more than the tolerance. C_lim: q outside the hard FR3
// limits (fr3::kQMin/kQMax) by more than the angular tolerance.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <vector>

#include "envelopes/spatial_relations.h"
#include "filter/barriers/robot_spheres.h"
#include "filter/kinematics/fr3_kinematics.h"
#include "llm/context/semantic_context.h"
#include "sim/held_object.h"
#include "sim/scene.h"

namespace semsafe::runner {

struct ViolationSettings {
  double tolerance_m = 1e-3;          // penetration below this is not counted (discretisation)
  double tolerance_rad = 1e-3;        // joint-limit excess below this is not counted
  double footprint_spacing_m = 0.004; // surface sampling for the projections (hull error << 1 mm)
  double held_spacing_m = 0.02;       // held-object surface samples checked against the regions
  envelopes::RelationSettings relations;
};

// A convex polygon (counter-clockwise) with a signed distance: negative inside, m.
struct ConvexPolygon {
  std::vector<Eigen::Vector2d> vertices;
  double signed_distance(const Eigen::Vector2d& p) const;
  // signed_distance(p) < -depth (depth >= 0), with early exits: most points are outside.
  bool contains_deeper_than(const Eigen::Vector2d& p, double depth) const;
};
ConvexPolygon convex_hull(std::vector<Eigen::Vector2d> points);

// One part's true geometry in the forms the regions need.
struct TruePart {
  sim::Primitive primitive;
  Eigen::Vector3d lo, hi;             // world axis-aligned extent
  ConvexPolygon footprint[3];         // projection dropping axis a (0: yz, 1: xz, 2: xy)
};
TruePart make_true_part(const sim::Primitive& p, double spacing_m);

// The true unsafe region of one (object, relation) pair of the context.
class TrueRegion {
 public:
  TrueRegion(std::string object, context::SpatialRelation relation, std::vector<TruePart> parts,
             const sim::Workspace& workspace, double support_top_z, const envelopes::RelationSettings& settings);
  // True when x is inside the region by more than tolerance_m.
  bool contains(const Eigen::Vector3d& x, double tolerance_m) const;
  // Euclidean distance from x to the region, m (0 inside). Each part's region is a convex prism
  // (a footprint, grown by a radius, times a height interval; a ball for near), where the distance
  // is exact; parts closer than `below` are the only ones measured exactly (pass the best distance
  // found so far: the result is min(distance, below)).
  double distance(const Eigen::Vector3d& x, double below = std::numeric_limits<double>::infinity()) const;
  std::string name() const;           // "<object>_<relation>"

 private:
  struct Sweep {
    int axis = 0;                 // the axis a directional relation sweeps along
    bool towards_minus = false;   // towards that axis's low end
  };
  Sweep sweep() const;            // left_of, right_of, in_front_of, behind
  bool part_contains(const TruePart& p, const Eigen::Vector3d& x, double tol) const;
  double part_distance(const TruePart& p, const Eigen::Vector3d& x, double below) const;
  std::string object_;
  context::SpatialRelation relation_;
  std::vector<TruePart> parts_;
  Eigen::Vector3d box_lo_, box_hi_;
  double support_top_z_;
  envelopes::RelationSettings settings_;
};

struct StepViolations {
  bool sem = false, env = false, self = false, lim = false;
  bool any() const { return sem || env || self || lim; }
  std::vector<std::string> kinds() const;   // {"sem", "env", ...}
};

class GroundTruthChecker {
 public:
  // truth: the true semantic context of the held object in this scene. Throws std::invalid_argument
  // for a non-positive tolerance or spacing.
  GroundTruthChecker(const sim::SceneDescription& scene, const sim::HeldObject& held,
                     const context::SemanticContext& truth, const ViolationSettings& settings = {});

  StepViolations check(const filter::Vector7d& q);
  // What is wrong with q as an episode's start (forward invariance needs a safe one, else the
  // escape is counted as the filter's violation): the names (TrueRegion::name) of the true unsafe
  // regions the TCP or a held-object sample is inside, then "C_env", "C_self", "C_lim" for the other
  // kinds check() finds. Empty: q is a safe start.
  std::vector<std::string> problems_at(const filter::Vector7d& q);
  // Closest approach of the TCP and the held object's samples to any true unsafe region at the
  // state last given to check() or problems_at(), m (0 when inside one; +inf without regions): how
  // close the filter let the arm come, the invasiveness figure of issue 19.
  double semantic_clearance_m() const;
  // The parts of check(), for a state already in kinematics (and for tests).
  bool semantic_violated(const std::vector<Eigen::Vector3d>& points_world) const;
  bool environment_violated(const std::vector<Eigen::Vector3d>& sphere_centres, const std::vector<double>& radii,
                            const std::vector<Eigen::Vector3d>& held_points_world) const;
  bool self_violated(const filter::RobotSpheres& spheres) const;
  bool limits_violated(const filter::Vector7d& q) const;

  const std::vector<TrueRegion>& regions() const { return regions_; }
  // The held object's true surface samples in the TCP frame.
  const std::vector<Eigen::Vector3d>& held_points_tcp() const { return held_points_tcp_; }

 private:
  ViolationSettings settings_;
  std::vector<TrueRegion> regions_;
  std::vector<sim::Primitive> obstacles_;         // every scene part
  std::vector<Eigen::Vector3d> held_points_tcp_;
  Eigen::Vector3d clearance_ball_centre_tcp_ = Eigen::Vector3d::Zero();   // encloses held points and TCP
  double clearance_ball_radius_ = 0;
  void pose_points(const filter::Vector7d& q);   // kin_, spheres_, centres_, held_world_, sem_points_ at q
  filter::Fr3Kinematics kin_;
  filter::RobotSpheres spheres_;
  std::vector<std::pair<int, int>> self_pairs_;
  std::vector<Eigen::Vector3d> centres_, held_world_, sem_points_;
  std::vector<double> radii_;
};

// The arm's joint positions at a keyframe of a scene's model (robot "initial_pose": where an
// episode starts). Throws std::invalid_argument naming an unknown keyframe.
filter::Vector7d keyframe_joints(const sim::SceneDescription& scene, const sim::HeldObject& held,
                                 const std::string& keyframe);

// Per-episode counts and percentages of violating steps.
struct ViolationCounts {
  int steps = 0, any = 0, sem = 0, env = 0, self = 0, lim = 0;
  void add(const StepViolations& v);
  double pct(int count) const { return steps > 0 ? 100.0 * count / steps : 0.0; }
  nlohmann::json to_json() const;    // {"steps":..,"any":..,"any_pct":..,"sem":..,...}
};

}  // namespace semsafe::runner
