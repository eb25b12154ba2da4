#include "objscan/hifi/fragment.h"

#include <chrono>

#include "objscan/core/parallel.h"
#include "objscan/hifi/loop_closure.h"
#include "objscan/posegraph/global_optimization.h"
#include "objscan/registration/cloud_ops.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tsdf/volume.h"

namespace objscan::hifi {

namespace {

using Clock = std::chrono::steady_clock;

double s_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Matrix6d symmetrised(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

// The tracked part of a fragment: poses, trusted edges, keyframes.
struct Tracked {
  std::vector<Pose> poses;                 // fragment_from_frame per node
  std::vector<Matrix6d> step_information;  // of the step into node k (k >= 1)
  std::vector<std::size_t> positions;      // node k's position in the span
  std::vector<Keyframe> keyframes;
};

// Step 1: tracks up to frames_per_fragment frames, stopping at a loss.
Tracked track(Fragment& f, std::span<const ScanFrame> frames, const PinholeCamera& camera, const HifiOptions& o) {
  Tracked t;
  tracking::Tracker tracker(camera, o.tracker);
  const std::size_t n = std::min(frames.size(), static_cast<std::size_t>(o.fragment.frames_per_fragment));
  const std::size_t k = static_cast<std::size_t>(o.fragment.keyframe_interval);
  for (std::size_t p = 0; p < n; ++p) {
    const ScanFrame& sf = frames[p];
    const tracking::FrameReport& r = tracker.track(sf.frame);
    ++f.stats.frames_offered;
    if (r.accepted) {
      f.frames.push_back({sf.ordinal, sf.frame.index, sf.frame.timestamp_s});
      t.poses.push_back(r.world_from_camera);
      t.step_information.push_back(t.poses.size() == 1 ? Matrix6d::Zero() : symmetrised(r.odometry.information));
      t.positions.push_back(p);
      if (o.fragment.loop_closures && (sf.ordinal - frames[0].ordinal) % k == 0)
        t.keyframes.push_back(make_keyframe(sf.frame, t.poses.size() - 1, camera, o.tracker));
    } else {
      ++f.stats.frames_rejected;
    }
    if (r.state == tracking::TrackState::kLost) {
      f.lost = true;
      f.loss = tracker.loss();
      break;
    }
  }
  f.gaps = tracker.gaps();
  if (!f.lost)
    if (std::optional<tracking::Gap> open = tracker.open_gap()) f.gaps.push_back(*open);  // at the fragment's end
  // The next fragment starts at this one's last tracked frame (shared, so the
  // two are chained exactly), or after a loss at the first frame that failed.
  const std::size_t last = t.positions.empty() ? 0 : t.positions.back();
  if (t.positions.empty()) {
    f.lost = true;
    f.next_ordinal = frames[0].ordinal + f.stats.frames_offered;
  } else if (f.lost || last == 0) {
    f.lost = true;  // (last == 0: sharing the first frame would not advance)
    f.next_ordinal = last + 1 < f.stats.frames_offered ? frames[last + 1].ordinal : frames[last].ordinal + 1;
  } else {
    f.next_ordinal = frames[last].ordinal;
  }
  return t;
}

posegraph::PoseGraph odometry_graph(const Tracked& t) {
  posegraph::PoseGraph g;
  g.nodes = t.poses;
  for (std::size_t n = 1; n < t.poses.size(); ++n) {
    posegraph::PoseGraphEdge e;
    e.i = static_cast<int>(n - 1);
    e.j = static_cast<int>(n);
    e.i_from_j = t.poses[n - 1].inverse() * t.poses[n];
    e.information = t.step_information[n];
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace

PointCloud fragment_cloud(std::span<const RgbdFrame* const> frames, const posegraph::PoseGraph& graph,
                          const PinholeCamera& camera, const HifiOptions& o) {
  tsdf::TsdfVolume volume(o.tracker.tsdf);
  // Colour registered to depth as the tracker fuses it (raw Kinect v1 such
  // as 7-Scenes): the fragment clouds' colours drive coloured ICP (stages 2, 4).
  tracking::ColorRegistrar registrar(o.tracker.preprocess.color_registration, o.tracker.tsdf.depth_min_m,
                                     o.tracker.tsdf.depth_max_m);
  for (std::size_t k = 0; k < frames.size(); ++k)
    volume.integrate(registrar.registered(camera, *frames[k]), camera, graph.nodes[k]);
  PointCloud cloud = volume.extract_point_cloud();
  if (cloud.points.size() > o.fragment.max_cloud_points)
    cloud = registration::voxel_downsample(cloud, o.fragment.cloud_voxel_m);
  return cloud;
}

Fragment make_fragment(int id, std::span<const ScanFrame> frames, const PinholeCamera& camera, const HifiOptions& o) {
  Fragment f;
  f.id = id;
  if (frames.empty()) return f;
  auto t0 = Clock::now();
  const Tracked t = track(f, frames, camera, o);
  f.stats.track_s = s_since(t0);
  if (f.frames.empty()) return f;
  f.graph = odometry_graph(t);
  f.stats.keyframes = t.keyframes.size();
  t0 = Clock::now();
  const LoopClosures lc = find_loop_closures(t.keyframes, t.poses, o);
  f.stats.loop_s = s_since(t0);
  f.stats.loop_closures_tried = lc.tried;
  f.stats.loop_closures_found = lc.edges.size();
  f.graph.edges.insert(f.graph.edges.end(), lc.edges.begin(), lc.edges.end());
  t0 = Clock::now();
  if (!lc.edges.empty()) {
    posegraph::GlobalOptimizationOptions go;
    go.preference_loop_closure = o.fragment.preference_loop_closure;
    go.max_correspondence_distance = o.fragment.max_correspondence_distance_m;
    const posegraph::GlobalOptimizationResult r = posegraph::global_optimization(f.graph, go);
    f.stats.loop_closures_pruned = r.pruned_edges.size();
  }
  f.stats.optimise_s = s_since(t0);
  t0 = Clock::now();
  std::vector<const RgbdFrame*> used;
  for (std::size_t p : t.positions) used.push_back(&frames[p].frame);
  f.cloud = fragment_cloud(used, f.graph, camera, o);
  f.stats.cloud_points = f.cloud.points.size();
  f.stats.integrate_s = s_since(t0);
  return f;
}

}  // namespace objscan::hifi
