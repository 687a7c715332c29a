#include "bench/runner/violations.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bench/runner/ground_truth_objects.h"
#include "core/fr3_spec.h"
#include "sim/sim_model.h"

namespace semsafe::runner {
namespace {

using context::SpatialRelation;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

Eigen::Vector2d drop_axis(const Eigen::Vector3d& x, int axis) {
  switch (axis) {
    case 0: return {x.y(), x.z()};
    case 1: return {x.x(), x.z()};
    default: return {x.x(), x.y()};
  }
}

bool same_label(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

bool within(double v, double lo, double hi, double tol) { return v >= lo + tol && v <= hi - tol; }

}  // namespace

ConvexPolygon convex_hull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  ConvexPolygon hull;
  if (pts.size() < 3) {
    hull.vertices = pts;
    return hull;
  }
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (const auto& p : pts) {   // Andrew's monotone chain, lower then upper
    while (k >= 2 && cross(h[k - 2], h[k - 1], p) <= 0) --k;
    h[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  hull.vertices = std::move(h);
  return hull;
}

double ConvexPolygon::signed_distance(const Eigen::Vector2d& p) const {
  const std::size_t n = vertices.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (n == 1) return (p - vertices[0]).norm();
  double min_edge = std::numeric_limits<double>::infinity();
  bool inside = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices[i];
    const Eigen::Vector2d& b = vertices[(i + 1) % n];
    const Eigen::Vector2d e = b - a;
    const double len2 = e.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
    min_edge = std::min(min_edge, (p - (a + t * e)).norm());
    if (n >= 3 && cross(a, b, p) < 0) inside = false;   // right of a counter-clockwise edge
  }
  if (n < 3) inside = false;
  return inside ? -min_edge : min_edge;
}

bool ConvexPolygon::contains_deeper_than(const Eigen::Vector2d& p, double depth) const {
  const std::size_t n = vertices.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i)   // right of a counter-clockwise edge: outside
    if (cross(vertices[i], vertices[(i + 1) % n], p) < 0) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices[i];
    const Eigen::Vector2d e = vertices[(i + 1) % n] - a;
    const double len2 = e.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
    if (!((p - (a + t * e)).norm() > depth)) return false;
  }
  return true;
}

TruePart make_true_part(const sim::Primitive& p, double spacing_m) {
  TruePart t;
  t.primitive = p;
  const auto samples = p.sample_surface(spacing_m);
  t.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  t.hi = -t.lo;
  for (const auto& s : samples) {
    t.lo = t.lo.cwiseMin(s);
    t.hi = t.hi.cwiseMax(s);
  }
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<Eigen::Vector2d> projected;
    projected.reserve(samples.size());
    for (const auto& s : samples) projected.push_back(drop_axis(s, axis));
    t.footprint[axis] = convex_hull(std::move(projected));
  }
  return t;
}

TrueRegion::TrueRegion(std::string object, SpatialRelation relation, std::vector<TruePart> parts,
                       const sim::Workspace& workspace, double support_top_z, const envelopes::RelationSettings& settings)
    : object_(std::move(object)), relation_(relation), parts_(std::move(parts)), support_top_z_(support_top_z),
      settings_(settings) {
  if (parts_.empty()) throw std::invalid_argument("true region " + name() + ": object has no parts");
  box_lo_ = parts_[0].lo;
  box_hi_ = parts_[0].hi;
  for (const auto& p : parts_) {
    box_lo_ = box_lo_.cwiseMin(p.lo);
    box_hi_ = box_hi_.cwiseMax(p.hi);
  }
  (void)workspace;   // the regions reach the workspace boundary by being unbounded on that side
}

std::string TrueRegion::name() const { return object_ + "_" + std::string(context::to_string(relation_)); }

bool TrueRegion::contains(const Eigen::Vector3d& x, double tol) const {
  if (relation_ == SpatialRelation::kInside)
    return (x.array() > box_lo_.array() + tol).all() && (x.array() < box_hi_.array() - tol).all();
  return std::any_of(parts_.begin(), parts_.end(), [&](const TruePart& p) { return part_contains(p, x, tol); });
}

TrueRegion::Sweep TrueRegion::sweep() const {
  // left_of sweeps along settings.left (-y by default), right_of opposite; in_front_of along
  // settings.front, behind opposite. The settings' directions are axis-aligned.
  const bool lateral = relation_ == SpatialRelation::kLeftOf || relation_ == SpatialRelation::kRightOf;
  Eigen::Vector3d d = lateral ? settings_.left : settings_.front;
  if (relation_ == SpatialRelation::kRightOf || relation_ == SpatialRelation::kBehind) d = -d;
  Sweep w;
  d.cwiseAbs().maxCoeff(&w.axis);
  w.towards_minus = d[w.axis] < 0;
  return w;
}

bool TrueRegion::part_contains(const TruePart& p, const Eigen::Vector3d& x, double tol) const {
  const double inf = std::numeric_limits<double>::infinity();
  // The extent box rejects most points before the polygon distance.
  auto in_box = [&](int axis, double grow) {
    for (int a = 0; a < 3; ++a)
      if (a != axis && (x[a] < p.lo[a] - grow || x[a] > p.hi[a] + grow)) return false;
    return true;
  };
  auto in_foot = [&](int axis) {
    return in_box(axis, 0.0) && p.footprint[axis].contains_deeper_than(drop_axis(x, axis), tol);
  };
  auto near_foot = [&](double r) {
    return in_box(2, r) && p.footprint[2].signed_distance(drop_axis(x, 2)) < r - tol;
  };
  switch (relation_) {
    // The height test first: it is cheaper than the footprint's.
    case SpatialRelation::kAbove: return within(x.z(), p.lo.z(), inf, tol) && in_foot(2);
    case SpatialRelation::kBelow: return within(x.z(), -inf, p.hi.z(), tol) && in_foot(2);
    case SpatialRelation::kUnder: return within(x.z(), support_top_z_, p.hi.z(), tol) && in_foot(2);
    case SpatialRelation::kOnTopOf:
      return within(x.z(), p.hi.z(), p.hi.z() + settings_.on_top_of_height_m, tol) && in_foot(2);
    case SpatialRelation::kAround:
      return near_foot(settings_.around_radius_m) && within(x.z(), p.lo.z(), p.hi.z() + settings_.around_radius_m, tol);
    case SpatialRelation::kNextTo:
      return near_foot(settings_.next_to_radius_m) && within(x.z(), p.lo.z(), p.hi.z(), tol);
    case SpatialRelation::kNear: return p.primitive.distance(x) < settings_.near_radius_m - tol;
    case SpatialRelation::kLeftOf:
    case SpatialRelation::kRightOf:
    case SpatialRelation::kInFrontOf:
    case SpatialRelation::kBehind: {
      const Sweep w = sweep();
      if (!in_foot(w.axis)) return false;
      return w.towards_minus ? within(x[w.axis], -inf, p.hi[w.axis], tol) : within(x[w.axis], p.lo[w.axis], inf, tol);
    }
    case SpatialRelation::kInside: break;   // handled for the whole object in contains()
  }
  return false;
}

namespace {

// Distance from v to the interval [lo, hi] (0 inside).
double interval_distance(double v, double lo, double hi) { return std::max({lo - v, v - hi, 0.0}); }

}  // namespace

double TrueRegion::distance(const Eigen::Vector3d& x, double below) const {
  double best = below;
  if (relation_ == SpatialRelation::kInside) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) d2 += std::pow(interval_distance(x[a], box_lo_[a], box_hi_[a]), 2);
    return std::min(best, std::sqrt(d2));
  }
  for (const TruePart& p : parts_) best = std::min(best, part_distance(p, x, best));
  return best;
}

double TrueRegion::part_distance(const TruePart& p, const Eigen::Vector3d& x, double below) const {
  const double inf = std::numeric_limits<double>::infinity();
  // A prism: the footprint across `axis` grown by r, times [lo, hi] along it. The extent box gives
  // a lower bound that skips the polygon when the part cannot beat `below`.
  auto prism = [&](int axis, double r, double lo, double hi) {
    const double along = interval_distance(x[axis], lo, hi);
    double box2 = along * along;
    for (int a = 0; a < 3; ++a)
      if (a != axis) box2 += std::pow(std::max(interval_distance(x[a], p.lo[a], p.hi[a]) - r, 0.0), 2);
    if (std::sqrt(box2) >= below) return below;
    const double across = std::max(p.footprint[axis].signed_distance(drop_axis(x, axis)) - r, 0.0);
    return std::min(below, std::sqrt(across * across + along * along));
  };
  const envelopes::RelationSettings& s = settings_;
  switch (relation_) {
    case SpatialRelation::kAbove: return prism(2, 0.0, p.lo.z(), inf);
    case SpatialRelation::kBelow: return prism(2, 0.0, -inf, p.hi.z());
    case SpatialRelation::kUnder: return prism(2, 0.0, support_top_z_, p.hi.z());
    case SpatialRelation::kOnTopOf: return prism(2, 0.0, p.hi.z(), p.hi.z() + s.on_top_of_height_m);
    case SpatialRelation::kAround: return prism(2, s.around_radius_m, p.lo.z(), p.hi.z() + s.around_radius_m);
    case SpatialRelation::kNextTo: return prism(2, s.next_to_radius_m, p.lo.z(), p.hi.z());
    case SpatialRelation::kNear: return std::min(below, std::max(p.primitive.distance(x) - s.near_radius_m, 0.0));
    case SpatialRelation::kLeftOf:
    case SpatialRelation::kRightOf:
    case SpatialRelation::kInFrontOf:
    case SpatialRelation::kBehind: {
      const Sweep w = sweep();
      return w.towards_minus ? prism(w.axis, 0.0, -inf, p.hi[w.axis]) : prism(w.axis, 0.0, p.lo[w.axis], inf);
    }
    case SpatialRelation::kInside: break;   // the whole object's box, in distance()
  }
  return below;
}

double GroundTruthChecker::semantic_clearance_m() const {
  double best = std::numeric_limits<double>::infinity();
  if (sem_points_.empty()) return best;
  // The TCP first (the last point) for a good bound; then a region is measured point by point
  // only if the ball around all the points could come closer than that bound.
  for (const auto& region : regions_) best = region.distance(sem_points_.back(), best);
  const Eigen::Vector3d centre =
      kin_.rotation(filter::kFrameTcp) * clearance_ball_centre_tcp_ + kin_.origin(filter::kFrameTcp);
  const double radius = clearance_ball_radius_;
  for (const auto& region : regions_) {
    if (best == 0) break;
    if (region.distance(centre, best + radius) - radius >= best) continue;
    for (const Eigen::Vector3d& x : sem_points_) best = region.distance(x, best);
  }
  return best;
}

std::vector<std::string> StepViolations::kinds() const {
  std::vector<std::string> k;
  if (sem) k.push_back("sem");
  if (env) k.push_back("env");
  if (self) k.push_back("self");
  if (lim) k.push_back("lim");
  return k;
}

GroundTruthChecker::GroundTruthChecker(const sim::SceneDescription& scene, const sim::HeldObject& held,
                                       const context::SemanticContext& truth, const ViolationSettings& settings)
    : settings_(settings) {
  if (!(settings.tolerance_m > 0) || !(settings.tolerance_rad > 0) || !(settings.footprint_spacing_m > 0) ||
      !(settings.held_spacing_m > 0))
    throw std::invalid_argument("violation settings: tolerances and spacings must be positive");
  const auto objects = ground_truth_objects(scene, settings.footprint_spacing_m * 2.5);
  const auto ws = envelope_workspace(scene);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::SceneObject& o = scene.objects[i];
    for (const auto& part : o.parts) obstacles_.push_back(part);
    std::vector<TruePart> parts;
    for (const auto& r : truth.unsafe_relations) {
      if (!same_label(r.object, o.label)) continue;
      if (parts.empty())
        for (const auto& part : o.parts) parts.push_back(make_true_part(part, settings.footprint_spacing_m));
      const double support_z = envelopes::support_top_below(objects[i], objects, ws);
      regions_.emplace_back(o.name, r.relation, parts, scene.workspace, support_z, settings.relations);
    }
  }
  for (const auto& part : held.parts)
    for (const auto& s : part.sample_surface(settings.held_spacing_m)) held_points_tcp_.push_back(s);   // already posed
  // The ball around the points C_sem checks (the held samples and the TCP, the origin), in the TCP
  // frame: rigid, so semantic_clearance_m() only poses its centre.
  for (const auto& x : held_points_tcp_) clearance_ball_centre_tcp_ += x;
  clearance_ball_centre_tcp_ /= static_cast<double>(held_points_tcp_.size() + 1);
  clearance_ball_radius_ = clearance_ball_centre_tcp_.norm();
  for (const auto& x : held_points_tcp_)
    clearance_ball_radius_ = std::max(clearance_ball_radius_, (x - clearance_ball_centre_tcp_).norm());
  for (int a = 0; a < spheres_.size(); ++a)
    for (int b = a + 1; b < spheres_.size(); ++b)
      if (!fr3::self_collision_excluded(spheres_.body(a), spheres_.body(b))) self_pairs_.emplace_back(a, b);
  for (int i = 0; i < spheres_.size(); ++i) radii_.push_back(spheres_.radius(i));
}

bool GroundTruthChecker::semantic_violated(const std::vector<Eigen::Vector3d>& points) const {
  for (const auto& region : regions_)
    for (const auto& x : points)
      if (region.contains(x, settings_.tolerance_m)) return true;
  return false;
}

bool GroundTruthChecker::environment_violated(const std::vector<Eigen::Vector3d>& centres,
                                              const std::vector<double>& radii,
                                              const std::vector<Eigen::Vector3d>& held_points) const {
  // The centre-distance bound settles most (sphere, part) pairs without the exact distance.
  auto closer_than = [](const sim::Primitive& part, const Eigen::Vector3d& x, double limit) {
    return part.distance_lower_bound(x) < limit && part.distance(x) < limit;
  };
  for (const auto& part : obstacles_) {
    for (std::size_t i = 0; i < centres.size(); ++i)
      if (closer_than(part, centres[i], radii[i] - settings_.tolerance_m)) return true;
    for (const auto& x : held_points)
      if (closer_than(part, x, -settings_.tolerance_m)) return true;
  }
  return false;
}

bool GroundTruthChecker::self_violated(const filter::RobotSpheres& s) const {
  for (const auto& [a, b] : self_pairs_)
    if ((s.center(a) - s.center(b)).norm() < s.radius(a) + s.radius(b) - settings_.tolerance_m) return true;
  return false;
}

bool GroundTruthChecker::limits_violated(const filter::Vector7d& q) const {
  for (int j = 0; j < 7; ++j)
    if (q[j] < fr3::kQMin[j] - settings_.tolerance_rad || q[j] > fr3::kQMax[j] + settings_.tolerance_rad) return true;
  return false;
}

void GroundTruthChecker::pose_points(const filter::Vector7d& q) {
  kin_.update(q);
  spheres_.update(kin_);
  centres_.resize(spheres_.size());
  for (int i = 0; i < spheres_.size(); ++i) centres_[i] = spheres_.center(i);
  const Eigen::Matrix3d& R = kin_.rotation(filter::kFrameTcp);
  const Eigen::Vector3d& p = kin_.origin(filter::kFrameTcp);
  held_world_.resize(held_points_tcp_.size());
  for (std::size_t i = 0; i < held_points_tcp_.size(); ++i) held_world_[i] = R * held_points_tcp_[i] + p;
  sem_points_ = held_world_;
  sem_points_.push_back(p);
}

StepViolations GroundTruthChecker::check(const filter::Vector7d& q) {
  pose_points(q);
  StepViolations v;
  v.sem = semantic_violated(sem_points_);
  v.env = environment_violated(centres_, radii_, held_world_);
  v.self = self_violated(spheres_);
  v.lim = limits_violated(q);
  return v;
}

std::vector<std::string> GroundTruthChecker::problems_at(const filter::Vector7d& q) {
  pose_points(q);
  std::vector<std::string> problems;
  for (const auto& region : regions_)
    if (std::any_of(sem_points_.begin(), sem_points_.end(),
                    [&](const Eigen::Vector3d& x) { return region.contains(x, settings_.tolerance_m); }))
      problems.push_back(region.name());
  if (environment_violated(centres_, radii_, held_world_)) problems.push_back("C_env");
  if (self_violated(spheres_)) problems.push_back("C_self");
  if (limits_violated(q)) problems.push_back("C_lim");
  return problems;
}

filter::Vector7d keyframe_joints(const sim::SceneDescription& scene, const sim::HeldObject& held,
                                 const std::string& keyframe) {
  // The episode's own model: the keyframe is read where the backend reads it.
  const auto model = sim::SimModel::build(scene, held);
  const int key = model->keyframe(keyframe);
  if (key < 0) throw std::invalid_argument("robot: initial_pose: unknown keyframe '" + keyframe + "'");
  const mjModel* m = model->model();
  filter::Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = m->key_qpos[key * m->nq + model->arm_qpos(j)];
  return q;
}

void ViolationCounts::add(const StepViolations& v) {
  ++steps;
  any += v.any();
  sem += v.sem;
  env += v.env;
  self += v.self;
  lim += v.lim;
}

nlohmann::json ViolationCounts::to_json() const {
  return {{"steps", steps}, {"any", any}, {"sem", sem}, {"env", env}, {"self", self}, {"lim", lim},
          {"any_pct", pct(any)}, {"sem_pct", pct(sem)}, {"env_pct", pct(env)}, {"self_pct", pct(self)},
          {"lim_pct", pct(lim)}};
}

}  // namespace semsafe::runner
