#include "objscan/hifi/loop_closure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

#include "objscan/core/parallel.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tracking/validation.h"

namespace objscan::hifi {

Keyframe make_keyframe(const RgbdFrame& frame, std::size_t node, const PinholeCamera& camera,
                       const tracking::TrackerOptions& options) {
  Keyframe k;
  k.node = node;
  k.index = frame.index;
  k.timestamp_s = frame.timestamp_s;
  tracking::PreprocessedFrame pre;
  tracking::preprocess(frame, camera, options.preprocess, pre);
  odometry::prepare_frame(pre.depth_filtered_m, pre.intensity, camera, options.odometry, k.prepared);
  return k;
}

namespace {

// The edge a <- b if the odometry holds, else nothing.
std::optional<posegraph::PoseGraphEdge> align_pair(const Keyframe& a, const Keyframe& b, const std::vector<Pose>& poses,
                                                   const HifiOptions& o) {
  const Pose guess = poses[a.node].inverse() * poses[b.node];  // a_from_b, the tracker's
  const odometry::OdometryResult r =
      odometry::estimate_motion(b.prepared, a.prepared, nullptr, guess, o.tracker.odometry);
  const double seconds = tracking::seconds_between(o.tracker, a.index, a.timestamp_s, b.index, b.timestamp_s);
  tracking::ValidationOptions vo = o.tracker.validation;
  vo.min_agreement = std::max(vo.min_agreement, o.fragment.min_loop_agreement);
  if (!tracking::validate(r, o.tracker.odometry.method, seconds, vo).ok()) return std::nullopt;
  const Pose correction = guess.inverse() * r.ref_from_cur;
  if (correction.translation().norm() > o.fragment.max_loop_correction_m ||
      rotation_angle(correction) * 180.0 / std::numbers::pi > o.fragment.max_loop_correction_deg)
    return std::nullopt;
  posegraph::PoseGraphEdge e;
  e.i = static_cast<int>(a.node);  // the reference: the information is for a left perturbation in frame a
  e.j = static_cast<int>(b.node);
  e.i_from_j = r.ref_from_cur;
  e.information = 0.5 * (r.information + r.information.transpose());
  e.uncertain = true;
  return e;
}

}  // namespace

LoopClosures find_loop_closures(const std::vector<Keyframe>& keyframes, const std::vector<Pose>& poses,
                                const HifiOptions& o) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t a = 0; a < keyframes.size(); ++a)
    for (std::size_t b = a + 1; b < keyframes.size(); ++b) pairs.emplace_back(a, b);
  std::vector<std::optional<posegraph::PoseGraphEdge>> found(pairs.size());
  parallel_for(0, static_cast<std::ptrdiff_t>(pairs.size()), [&](std::ptrdiff_t p) {
    const auto [a, b] = pairs[static_cast<std::size_t>(p)];
    found[static_cast<std::size_t>(p)] = align_pair(keyframes[a], keyframes[b], poses, o);
  });
  LoopClosures out;
  out.tried = pairs.size();
  for (auto& e : found)
    if (e) out.edges.push_back(*e);
  return out;
}

}  // namespace objscan::hifi
