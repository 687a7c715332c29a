// The installed package's example: builds the cup-of-water safety filter for the {laptop, books}
// scene from the installed data (scene, held-object catalogue, ground-truth context) and certifies
// one joint-velocity command. Prints one "consumer: key value" line per fact; exits 1 with a
// one-line error otherwise.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <vector>

#include "bench/runner/ground_truth_context.h"
#include "bench/runner/ground_truth_objects.h"
#include "core/data_dir.h"
#include "core/fr3_spec.h"
#include "envelopes/bounding_fitter.h"
#include "envelopes/build_envelopes.h"
#include "filter/safety_filter.h"
#include "filter/semantic_adapter.h"
#include "sim/held_object.h"
#include "sim/scene.h"

namespace {

using semsafe::filter::Vector7d;

// The held object as the filter sees it: each part's half-extents box in the TCP frame.
semsafe::filter::HeldObject filter_held(const semsafe::sim::HeldObject& held) {
  std::vector<semsafe::filter::HeldPartBox> boxes;
  for (const auto& p : held.parts) {
    semsafe::filter::HeldPartBox b;
    b.center_tcp = p.pose.translation();
    b.rotation_tcp = p.pose.linear();
    b.half_extents = p.size;
    boxes.push_back(b);
  }
  return semsafe::filter::make_held_object(held.name, boxes);
}

int run() {
  namespace ss = semsafe;
  const ss::core::DataDir data = ss::core::locate_data_dir();
  std::printf("consumer: data %s (%s)\n", data.path.c_str(), data.origin);

  const ss::sim::SceneDescription scene = ss::sim::load_scene("laptop_books");
  const ss::sim::HeldObject held = ss::sim::load_held_object("cup of water");
  const auto context = ss::runner::ground_truth_context(ss::runner::default_cases_path(), held.name, scene.labels());
  const auto envelopes = ss::envelopes::build_envelopes(ss::runner::ground_truth_objects(scene), context,
                                                        ss::runner::envelope_workspace(scene),
                                                        ss::envelopes::BoundingSuperquadricFitter());
  const ss::filter::FilterSettings settings;
  ss::filter::SafetyFilter filter(settings, ss::filter::make_filter_scene(envelopes, context, settings, filter_held(held)));
  std::printf("consumer: groups %zu\n", filter.group_names().size());

  // The ready pose turned towards the books, clear of every envelope; a slow turn of joint 1.
  Vector7d q = Eigen::Map<const Vector7d>(ss::fr3::kReady.data());
  q[0] = 0.33;
  Vector7d u_cmd = Vector7d::Zero();
  u_cmd[0] = 0.1;
  const ss::filter::FilterResult r = filter.certify(q, u_cmd);
  double min_h = std::numeric_limits<double>::infinity();
  for (double h : r.group_h) min_h = std::min(min_h, h);
  std::printf("consumer: status %s\n", ss::filter::to_string(r.status));
  std::printf("consumer: min_h %.4f\n", min_h);
  std::printf("consumer: u_cert_minus_u_cmd_rad_s %.6f\n", (r.u_cert - u_cmd).norm());
  return r.u_cert.allFinite() ? 0 : 1;
}

}  // namespace

int main() {
  try {
    return run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semsafe_consumer: %s\n", e.what());
    return 1;
  }
}
