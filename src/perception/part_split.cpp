#include "perception/part_split.h"

#include "perception/axis_bounds.h"
#include "perception/point_cloud.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace semsafe::perception {
namespace {

// Mean and covariance (unnormalised) in one pass: the split runs them over large clouds many times.
struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  size_t n = 0;
};

template <class Keep>
Moments moments_of(const PointList& pts, Keep keep) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  Moments m;
  if (pts.empty()) return m;
  const Eigen::Vector3d ref = pts.front();   // shifted sums keep the cancellation small
  for (const auto& p : pts) {
    if (!keep(p)) continue;
    const Eigen::Vector3d d = p - ref;
    sum += d;
    xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z();
    yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
    ++m.n;
  }
  if (m.n == 0) return m;
  const Eigen::Vector3d c = sum / static_cast<double>(m.n);
  m.mean = ref + c;
  m.scatter << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  m.scatter -= static_cast<double>(m.n) * c * c.transpose();
  return m;
}

Moments moments_of(const PointList& pts) {
  return moments_of(pts, [](const Eigen::Vector3d&) { return true; });
}

// Least-squares plane through the points within threshold of `plane`.
Plane refit_plane(const PointList& pts, const Plane& plane, double threshold) {
  const Moments m = moments_of(pts, [&](const Eigen::Vector3d& p) { return std::abs(plane.distance(p)) <= threshold; });
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m.scatter);
  Plane out;
  out.normal = eig.eigenvectors().col(0);   // smallest eigenvalue
  out.offset = -out.normal.dot(m.mean);
  return out;
}

// The shifted sums of moments_of, accumulated point by point (the first point added is the
// reference), so that several parts' moments come out of one pass over the cloud with the same sums
// in the same order as moments_of over each materialised part.
struct ScatterSums {
  Eigen::Vector3d ref = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  size_t n = 0;
  void add(const Eigen::Vector3d& p) {
    if (n == 0) ref = p;
    const Eigen::Vector3d d = p - ref;
    sum += d;
    xx += d.x() * d.x(), xy += d.x() * d.y(), xz += d.x() * d.z();
    yy += d.y() * d.y(), yz += d.y() * d.z(), zz += d.z() * d.z();
    ++n;
  }
  // The eigenvectors of the scatter, as principal_box_volume takes them.
  Eigen::Matrix3d axes() const {
    const Eigen::Vector3d c = sum / static_cast<double>(n);
    Eigen::Matrix3d scatter;
    scatter << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    scatter -= static_cast<double>(n) * c * c.transpose();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors();
  }
};

double box_volume(const AxisBounds& box, size_t n) { return n < 2 ? 0.0 : (box.hi() - box.lo()).prod(); }

// A box along the columns of `axes`, as AxisBounds spans it.
struct OrientedBox {
  Eigen::Matrix3d axes;
  Eigen::Vector3d lo, hi;
  OrientedBox(const Eigen::Matrix3d& a, const AxisBounds& b) : axes(a), lo(b.lo()), hi(b.hi()) {}
  bool contains(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d q = axes.transpose() * x;
    return (q.array() >= lo.array()).all() && (q.array() <= hi.array()).all();
  }
};

Eigen::Matrix3d principal_frame(const PointList& points) {
  return points.size() < 2 ? Eigen::Matrix3d::Identity()
                           : Eigen::Matrix3d(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moments_of(points).scatter).eigenvectors());
}

OrientedBox principal_box(const PointList& points) {
  const Eigen::Matrix3d R = principal_frame(points);
  AxisBounds box(R);
  for (const auto& p : points) box.add(p);
  return {R, box};
}

// Share of the space a split gives up that `seen` saw empty: lattice points inside a 32-sided hull
// of the cloud (its box along the world axes, their diagonals and its principal axes) and outside
// every part's box. 1 when the split gives up (almost) nothing.
double seen_empty_share(const PointList& pts, const std::vector<OrientedBox>& parts, const SeenThrough& seen) {
  std::vector<Eigen::Vector3d> dirs;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i > 0 || (i == 0 && (j > 0 || (j == 0 && k > 0)))) dirs.push_back(Eigen::Vector3d(i, j, k).normalized());
  const Eigen::Matrix3d P = principal_frame(pts);
  for (int c = 0; c < 3; ++c) dirs.push_back(P.col(c));
  std::vector<double> lo(dirs.size(), 1e300), hi(dirs.size(), -1e300);
  for (const auto& p : pts)
    for (size_t d = 0; d < dirs.size(); ++d) {
      const double s = dirs[d].dot(p);
      lo[d] = std::min(lo[d], s), hi[d] = std::max(hi[d], s);
    }
  Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(1e300), box_hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : pts) box_lo = box_lo.cwiseMin(p), box_hi = box_hi.cwiseMax(p);
  constexpr int kLattice = 12;   // per axis: the share is compared with 0.5, not measured finely
  int given_up = 0, empty = 0;
  for (int i = 0; i < kLattice; ++i)
    for (int j = 0; j < kLattice; ++j)
      for (int k = 0; k < kLattice; ++k) {
        const Eigen::Vector3d f((i + 0.5) / kLattice, (j + 0.5) / kLattice, (k + 0.5) / kLattice);
        const Eigen::Vector3d x = box_lo + (box_hi - box_lo).cwiseProduct(f);
        bool in_hull = true;
        for (size_t d = 0; d < dirs.size() && in_hull; ++d) {
          const double s = dirs[d].dot(x);
          in_hull = s >= lo[d] && s <= hi[d];
        }
        if (!in_hull || std::any_of(parts.begin(), parts.end(), [&x](const OrientedBox& b) { return b.contains(x); }))
          continue;
        ++given_up;
        empty += seen.seen_empty(x) ? 1 : 0;
      }
  constexpr int kNothing = 8;   // fewer lattice points given up: the split carves (almost) nothing
  return given_up < kNothing ? 1.0 : static_cast<double>(empty) / given_up;
}

// `owned`, when not null, is `pts` itself and may be reordered and moved from: the slab part is
// then compacted in place (no fresh copy of a 73k-point table top; new pages are costly here).
// Nothing is copied before the split is accepted.
// `seen`, when not null, holds the free-space evidence of the whole object (see
// PartSplitOptions::min_seen_empty_share).
bool try_split(const PointList& pts, PointList* owned, const PartSplitOptions& o, std::uint64_t seed,
               const SeenThrough* seen, std::vector<PointList>& out) {
  bool found = false;
  const Plane plane = fit_plane_ransac(pts, o.plane_threshold_m, o.ransac_iterations, seed, found);
  if (!found) return false;
  // The slab around the dominant plane is one part (a keyboard with its edges, a table top);
  // what is left falls apart into connected pieces (the screen, the table legs).
  auto in_slab_part = [&](const Eigen::Vector3d& p) { return std::abs(plane.distance(p)) <= o.slab_m; };
  size_t in_slab = 0;
  for (const auto& p : pts) in_slab += in_slab_part(p) ? 1 : 0;
  const size_t min_points =
      std::max<size_t>(static_cast<size_t>(o.min_part_points), static_cast<size_t>(o.min_part_fraction * pts.size()));
  if (in_slab < min_points || pts.size() - in_slab < static_cast<size_t>(o.min_part_points)) return false;
  PointList rest;
  rest.reserve(pts.size() - in_slab);
  for (const auto& p : pts)
    if (!in_slab_part(p)) rest.push_back(p);
  std::vector<PointList> pieces = connected_components(rest, o.connect_radius_m);
  // others[i] is part i + 1; part 0, the slab, stays a filter over pts until the split is kept.
  std::vector<PointList> others, crumbs;
  for (auto& piece : pieces)
    (piece.size() >= static_cast<size_t>(o.min_part_points) ? others : crumbs).push_back(std::move(piece));
  if (others.empty() || static_cast<int>(others.size() + 1) > o.max_parts) return false;
  auto for_each_in_slab = [&](auto&& f) {
    for (const auto& p : pts)
      if (in_slab_part(p)) f(p);
  };
  // One pass for the moments of the whole cloud and of the slab, and the slab's box.
  ScatterSums whole_sums, slab_sums;
  AxisBounds slab_box(Eigen::Matrix3d::Identity());
  for (const auto& p : pts) {
    whole_sums.add(p);
    if (in_slab_part(p)) slab_sums.add(p), slab_box.add(p);
  }
  // Crumbs stay enclosed, with the part whose bounding box is nearest to them.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  boxes.emplace_back(slab_box.lo(), slab_box.hi());
  for (const auto& part : others) {
    AxisBounds box(Eigen::Matrix3d::Identity());
    for (const auto& p : part) box.add(p);
    boxes.emplace_back(box.lo(), box.hi());
  }
  std::vector<const PointList*> slab_crumbs;
  size_t slab_crumb_points = 0;
  for (const auto& crumb : crumbs) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : crumb) c += p;
    c /= static_cast<double>(crumb.size());
    size_t best = 0;
    double best_d = 1e300;
    for (size_t i = 0; i < boxes.size(); ++i) {
      const double d = (c - c.cwiseMax(boxes[i].first).cwiseMin(boxes[i].second)).norm();
      if (d < best_d) best_d = d, best = i;
    }
    if (best == 0) {
      slab_crumbs.push_back(&crumb);
      slab_crumb_points += crumb.size();
    } else {
      others[best - 1].insert(others[best - 1].end(), crumb.begin(), crumb.end());
    }
  }
  // The slab part is the slab's points, then its crumbs: principal_box_volume of that sequence.
  for (const PointList* crumb : slab_crumbs)
    for (const auto& p : *crumb) slab_sums.add(p);
  // One pass for both principal-axes boxes.
  AxisBounds whole_box(whole_sums.n < 2 ? Eigen::Matrix3d::Identity() : whole_sums.axes());
  const Eigen::Matrix3d slab_axes = slab_sums.n < 2 ? Eigen::Matrix3d::Identity() : slab_sums.axes();
  AxisBounds slab_part_box(slab_axes);
  for (const auto& p : pts) {
    whole_box.add(p);
    if (in_slab_part(p)) slab_part_box.add(p);
  }
  for (const PointList* crumb : slab_crumbs)
    for (const auto& p : *crumb) slab_part_box.add(p);
  const double whole = box_volume(whole_box, whole_sums.n);
  double sum = box_volume(slab_part_box, slab_sums.n);
  for (const auto& part : others) sum += principal_box_volume(part);
  if (!(whole > 0.0) || sum > o.max_volume_ratio * whole) return false;
  if (seen && seen->has_cameras()) {
    std::vector<OrientedBox> part_boxes{OrientedBox(slab_axes, slab_part_box)};
    for (const auto& part : others) part_boxes.push_back(principal_box(part));
    if (seen_empty_share(pts, part_boxes, *seen) < o.min_seen_empty_share) return false;
  }
  PointList slab;
  if (owned) {
    size_t kept = 0;
    for (size_t i = 0; i < owned->size(); ++i)
      if (in_slab_part((*owned)[i])) (*owned)[kept++] = (*owned)[i];
    owned->resize(kept);   // the crumbs below fit in the freed room: no reallocation
    slab = std::move(*owned);
  } else {
    slab.reserve(in_slab + slab_crumb_points);
    for_each_in_slab([&](const Eigen::Vector3d& p) { slab.push_back(p); });
  }
  for (const PointList* crumb : slab_crumbs) slab.insert(slab.end(), crumb->begin(), crumb->end());
  out.clear();
  out.push_back(std::move(slab));
  for (auto& part : others) out.push_back(std::move(part));
  return true;
}

// Hands the leaves of the split of `pts` to leaf(points, movable) in depth-first order; `owned`
// as in try_split (the caller's points are borrowed, the pieces of a split are owned).
template <class Leaf>
void split_recursive(const PointList& pts, PointList* owned, const PartSplitOptions& o, std::uint64_t seed, int depth,
                     const SeenThrough* seen, Leaf& leaf) {
  std::vector<PointList> parts;
  if (depth < o.max_depth && try_split(pts, owned, o, seed, seen, parts)) {
    for (size_t i = 0; i < parts.size(); ++i)
      split_recursive(parts[i], &parts[i], o, seed * 31 + i + 1, depth + 1, seen, leaf);
    return;
  }
  leaf(pts, owned);
}

// How many of the n points (x, y, z arrays) lie within threshold of the plane n . p + off = 0: the
// same sum as Plane::distance (terms left to right, then the offset). Counted in doubles, which
// vectorises (counts up to 2^53 are exact).
size_t count_within(const double* x, const double* y, const double* z, size_t n, double nx, double ny, double nz,
                    double off, double threshold) {
  double count = 0.0;
  for (size_t j = 0; j < n; ++j) count += std::abs(nx * x[j] + ny * y[j] + nz * z[j] + off) <= threshold ? 1.0 : 0.0;
  return static_cast<size_t>(count);
}

}  // namespace

Plane fit_plane_ransac(const PointList& points, double threshold_m, int iterations, std::uint64_t seed, bool& found) {
  found = false;
  Plane best;
  if (points.size() < 3) return best;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, points.size() - 1);
  // Hypotheses are scored on at most 2000 sampled points: the inlier share is what matters. The
  // scored points are held as arrays of x, y, z so that the count vectorises.
  std::vector<double> xs, ys, zs;
  const size_t n_scored = std::min<size_t>(points.size(), 2000);
  xs.reserve(n_scored), ys.reserve(n_scored), zs.reserve(n_scored);
  auto score_point = [&](const Eigen::Vector3d& p) { xs.push_back(p.x()), ys.push_back(p.y()), zs.push_back(p.z()); };
  if (points.size() <= 2000) {
    for (const auto& p : points) score_point(p);
  } else {
    for (int i = 0; i < 2000; ++i) score_point(points[pick(rng)]);
  }
  // A hypothesis is dropped as soon as the points left cannot lift it above the best count (it
  // would lose the strict comparison anyway): most fail within the first few blocks.
  constexpr size_t kBlock = 64;
  size_t best_count = 0;
  for (int it = 0; it < iterations; ++it) {
    const Eigen::Vector3d& p0 = points[pick(rng)];
    const Eigen::Vector3d& p1 = points[pick(rng)];
    const Eigen::Vector3d& p2 = points[pick(rng)];
    const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
    if (n.norm() < 1e-9) continue;
    Plane cand;
    cand.normal = n.normalized();
    cand.offset = -cand.normal.dot(p0);
    const double nx = cand.normal.x(), ny = cand.normal.y(), nz = cand.normal.z(), off = cand.offset;
    size_t count = 0;
    for (size_t start = 0; start < n_scored; start += kBlock) {
      if (count + (n_scored - start) <= best_count) break;
      const size_t len = std::min(kBlock, n_scored - start);
      count += count_within(xs.data() + start, ys.data() + start, zs.data() + start, len, nx, ny, nz, off, threshold_m);
    }
    if (count > best_count) best_count = count, best = cand;
  }
  if (best_count < 3) return best;
  found = true;
  return refit_plane(points, best, threshold_m);
}

double principal_box_volume(const PointList& points) {
  if (points.size() < 2) return 0.0;
  const Moments m = moments_of(points);
  const Eigen::Matrix3d R = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m.scatter).eigenvectors();
  AxisBounds box(R);
  for (const auto& p : points) box.add(p);
  return (box.hi() - box.lo()).prod();
}

std::vector<PointList> connected_components(const PointList& points, double radius_m) {
  // Cells of size radius; occupied cells that touch (26-neighbourhood) are connected.
  VoxelGrid cells(static_cast<float>(radius_m));
  std::vector<std::int32_t> cell_of(points.size());
  for (size_t i = 0; i < points.size(); ++i) cell_of[i] = cells.insert_key_of(points[i].cast<float>());
  std::vector<std::int32_t> parent(cells.size());
  for (size_t c = 0; c < parent.size(); ++c) parent[c] = static_cast<std::int32_t>(c);
  auto root = [&parent](std::int32_t c) {
    while (parent[static_cast<size_t>(c)] != c) c = parent[static_cast<size_t>(c)] = parent[static_cast<size_t>(parent[static_cast<size_t>(c)])];
    return c;
  };
  // Connectivity is a property of cells: each cell is joined with its neighbours once, found from
  // the first point in it.
  std::vector<std::int32_t> neighbours;
  std::vector<char> joined(cells.size(), 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const auto c = static_cast<size_t>(cell_of[i]);
    if (joined[c]) continue;
    joined[c] = 1;
    cells.neighbour_cells(points[i].cast<float>(), neighbours);
    for (std::int32_t n : neighbours) {
      const std::int32_t a = root(cell_of[i]), b = root(n);
      if (a != b) parent[static_cast<size_t>(a)] = b;
    }
  }
  std::vector<std::int32_t> component(cells.size(), -1);
  std::vector<PointList> out;
  for (size_t i = 0; i < points.size(); ++i) {
    const std::int32_t r = root(cell_of[i]);
    if (component[static_cast<size_t>(r)] < 0) {
      component[static_cast<size_t>(r)] = static_cast<std::int32_t>(out.size());
      out.emplace_back();
    }
    out[static_cast<size_t>(component[static_cast<size_t>(r)])].push_back(points[i]);
  }
  return out;
}

namespace {

// Principal axes of the points (columns, largest variance first).
Eigen::Matrix3d principal_axes(const PointList& points) {
  const Eigen::Matrix3d R = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moments_of(points).scatter).eigenvectors();
  Eigen::Matrix3d out;
  for (int c = 0; c < 3; ++c) out.col(c) = R.col(2 - c);
  return out;
}

struct Tail {
  double cut = 0.0;        // coordinate along the axis where the body begins
  bool low_end = true;     // the tail is below the cut (else above)
  double length_m = 0.0;
};

// The longest slender run at either end of the cloud along `axis` (unit), if any qualifies.
bool find_tail(const PointList& pts, const Eigen::Vector3d& axis, const PartSplitOptions& o, Tail& tail) {
  // Two directions perpendicular to the axis for the cross-section width.
  const Eigen::Vector3d b = axis.unitOrthogonal(), c = axis.cross(b);
  double lo = 1e300, hi = -1e300;
  for (const auto& p : pts) lo = std::min(lo, axis.dot(p)), hi = std::max(hi, axis.dot(p));
  const int bins = static_cast<int>(std::ceil((hi - lo) / o.slender_slice_m)) + 1;
  if (bins < 3 || bins > 100000) return false;
  struct Slice {
    double b0 = 1e300, b1 = -1e300, c0 = 1e300, c1 = -1e300;
    int n = 0;
    double width() const { return n == 0 ? 0.0 : std::max(b1 - b0, c1 - c0); }
  };
  std::vector<Slice> slices(static_cast<size_t>(bins));
  for (const auto& p : pts) {
    Slice& s = slices[static_cast<size_t>(std::min(bins - 1, static_cast<int>((axis.dot(p) - lo) / o.slender_slice_m)))];
    const double pb = b.dot(p), pc = c.dot(p);
    s.b0 = std::min(s.b0, pb), s.b1 = std::max(s.b1, pb), s.c0 = std::min(s.c0, pc), s.c1 = std::max(s.c1, pc);
    ++s.n;
  }
  bool found = false;
  for (const bool low : {true, false}) {
    // Slender slices from this end; the run ends at the first wide slice.
    int run = 0, tail_points = 0;
    double tail_width = 0.0;
    for (int k = 0; k < bins; ++k) {
      const Slice& s = slices[static_cast<size_t>(low ? k : bins - 1 - k)];
      if (s.width() > o.slender_max_width_m) break;
      ++run;
      tail_points += s.n;
      tail_width = std::max(tail_width, s.width());
    }
    if (run == bins || tail_points < o.slender_min_points) continue;
    // Trailing empty slices belong to the gap before the body, not to the tail's length.
    double body_width = 0.0;
    int body_points = 0;
    for (int k = run; k < bins; ++k) {
      const Slice& s = slices[static_cast<size_t>(low ? k : bins - 1 - k)];
      body_width = std::max(body_width, s.width());
      body_points += s.n;
    }
    const double length = run * o.slender_slice_m;
    if (length < o.slender_min_length_m || body_points < o.min_part_points ||
        body_width < o.slender_body_ratio * std::max(tail_width, 0.5 * o.slender_slice_m))
      continue;
    if (found && length <= tail.length_m) continue;
    found = true;
    tail.low_end = low;
    tail.cut = low ? lo + run * o.slender_slice_m : lo + (bins - run) * o.slender_slice_m;
    tail.length_m = length;
  }
  return found;
}

// The tails of find_slender_tails; `body` is filled only when a tail was cut (else the body is
// `points` itself, not copied).
std::vector<SlenderTail> cut_slender_tails(const PointList& points, const PartSplitOptions& o, PointList& body) {
  std::vector<SlenderTail> tails;
  body.clear();
  if (!o.split_slender_tails || static_cast<int>(points.size()) < o.min_part_points + o.slender_min_points) return tails;
  // Strings hang along gravity (world z); the principal axis covers other slender appendages.
  const Eigen::Matrix3d P = principal_axes(points);
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(Eigen::Vector3d::UnitZ()), Eigen::Vector3d(P.col(0))}) {
    // A tail at each end at most: a body with a string below and a stick above is two tails.
    for (int end = 0; end < 2; ++end) {
      const PointList& current = tails.empty() ? points : body;
      Tail t;
      if (!find_tail(current, axis, o, t)) break;
      SlenderTail tail;
      tail.outward = t.low_end ? Eigen::Vector3d(-axis) : axis;
      PointList rest;
      for (const auto& p : current) {
        const double s = axis.dot(p);
        ((t.low_end ? s < t.cut : s >= t.cut) ? tail.points : rest).push_back(p);
      }
      if (tail.points.size() < static_cast<size_t>(o.slender_min_points) || rest.size() < static_cast<size_t>(o.min_part_points))
        break;
      tails.push_back(std::move(tail));
      body = std::move(rest);
    }
  }
  return tails;
}

}  // namespace

TailSplit find_slender_tails(const PointList& points, const PartSplitOptions& o) {
  TailSplit out;
  out.tails = cut_slender_tails(points, o, out.body);
  if (out.tails.empty()) out.body = points;
  return out;
}

PointList with_extended_free_end(const SlenderTail& tail, double extension_m, double slice_m, const FloorBelow& floor_below) {
  PointList out = tail.points;
  if (tail.points.empty()) return out;
  double end = -1e300;
  Eigen::Vector3d end_point = tail.points.front();
  for (const auto& p : tail.points)
    if (tail.outward.dot(p) > end) end = tail.outward.dot(p), end_point = p;
  if (floor_below && tail.outward.z() < -0.7) {
    if (const auto floor = floor_below(end_point); floor && *floor < end_point.z())
      extension_m = std::max(extension_m, (end_point.z() - *floor) / -tail.outward.z());
  }
  if (!(extension_m > 0.0)) return out;
  for (const auto& p : tail.points)
    if (tail.outward.dot(p) >= end - slice_m) out.push_back(p + extension_m * tail.outward);
  return out;
}

std::vector<PointList> split_into_parts(const PointList& points, const PartSplitOptions& options, const Viewpoints& cameras) {
  // Rays are blocked and ended by the whole object's surface, not by the piece being split.
  const SeenThrough seen(points, cameras);
  PointList body;
  std::vector<SlenderTail> tails = cut_slender_tails(points, options, body);
  std::vector<PointList> parts;
  auto keep = [&parts](const PointList& part, PointList* movable) {
    if (movable) parts.push_back(std::move(*movable));
    else parts.push_back(part);
  };
  if (tails.empty()) split_recursive(points, nullptr, options, options.seed, 0, &seen, keep);
  else split_recursive(body, &body, options, options.seed, 0, &seen, keep);
  for (auto& t : tails) parts.push_back(std::move(t.points));
  return parts;
}

ObjectEnvelope fit_object_envelope(const PointList& points, double margin_m, const PartSplitOptions& split,
                                   const SuperquadricFitOptions& fit, const FloorBelow& floor_below,
                                   const Viewpoints& cameras) {
  if (points.size() < 4)
    throw std::invalid_argument("object envelope: needs at least 4 points, got " + std::to_string(points.size()));
  ObjectEnvelope env;
  auto fit_part = [&](const PointList& part, PointList* /*movable*/) {
    SuperquadricFit f = fit_superquadric(part, margin_m, fit);
    env.max_growth_factor = std::max(env.max_growth_factor, f.growth_factor);
    env.max_growth_m = std::max(env.max_growth_m, f.max_growth_m);
    env.parts.push_back(f.envelope);
    env.fits.push_back(std::move(f));
  };
  // Parts are fitted as they come out of the split, which copies nothing it does not cut off.
  PointList body;
  const std::vector<SlenderTail> tails = cut_slender_tails(points, split, body);
  const SeenThrough seen(points, cameras);
  if (tails.empty()) split_recursive(points, nullptr, split, split.seed, 0, &seen, fit_part);
  else split_recursive(body, &body, split, split.seed, 0, &seen, fit_part);
  for (const auto& t : tails)
    fit_part(with_extended_free_end(t, split.slender_end_extension_m, split.slender_slice_m, floor_below), nullptr);
  return env;
}

}  // namespace semsafe::perception
