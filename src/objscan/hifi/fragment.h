// Stage 1 of the high-fidelity pipeline: one fragment (Choi, Zhou, Koltun,
// CVPR 2015, sec. 3 "Fragment construction"; Open3D make_fragments.py).
//   1. frame-to-model tracking (tracking::Tracker, fresh per fragment; the
//      fragment's frame is its first camera): trusted odometry edges;
//   2. keyframe loop closures: every keyframe_interval-th frame is a
//      keyframe; each keyframe pair is aligned frame to frame
//      (odometry::estimate_motion without a model) from the tracker's
//      relative pose and, if tracking::validate accepts it, enters the graph
//      as an uncertain edge with the odometry's information matrix;
//   3. posegraph::global_optimization (line processes prune false closures);
//   4. the frames fused at the optimised poses into a TSDF, its zero-crossing
//      points with normals and colours are the fragment's cloud.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/geometry.h"
#include "objscan/hifi/options.h"
#include "objscan/posegraph/pose_graph.h"

namespace objscan::hifi {

// A frame of the scan held in memory while its fragment is made.
struct ScanFrame {
  std::size_t ordinal = 0;  // position in the scan: frames read before it (unreadable ones included)
  RgbdFrame frame;
};

// A tracked frame of a fragment (node k of its graph is frames[k]).
struct FragmentFrame {
  std::size_t ordinal = 0;
  std::int64_t index = 0;    // RgbdFrame::index
  double timestamp_s = 0.0;  // RgbdFrame::timestamp_s
};

struct FragmentStats {
  std::size_t frames_offered = 0;        // frames given to the tracker (tracked or rejected)
  std::size_t frames_rejected = 0;       // rejected by validation
  std::size_t keyframes = 0;
  std::size_t loop_closures_tried = 0;   // keyframe pairs aligned
  std::size_t loop_closures_found = 0;   // accepted: uncertain edges of the graph
  std::size_t loop_closures_pruned = 0;  // removed by the line process
  std::size_t cloud_points = 0;
  double track_s = 0.0, loop_s = 0.0, optimise_s = 0.0, integrate_s = 0.0;
};

struct Fragment {
  int id = 0;
  std::vector<FragmentFrame> frames;  // the tracked frames in order
  posegraph::PoseGraph graph;         // optimised; nodes fragment_from_frame (node 0 = identity)
  PointCloud cloud;                   // in the fragment's frame; emptied in HifiResult (on disk)
  // Tracking was lost: the next fragment starts at the first frame that
  // failed and has no odometry to this one (stage 2 registers the pair globally).
  bool lost = false;
  std::optional<tracking::LossInfo> loss;
  std::vector<tracking::Gap> gaps;  // frames rejected inside the fragment before tracking resumed
  std::size_t next_ordinal = 0;  // where the next fragment starts (this one's last frame unless lost)
  FragmentStats stats;
};

// Makes fragment `id` from `frames` (the scan from the fragment's first frame
// on; it uses at most frames_per_fragment of them). An empty result
// (frames.empty()) means no frame could be tracked.
Fragment make_fragment(int id, std::span<const ScanFrame> frames, const PinholeCamera& camera,
                       const HifiOptions& options);

// Fuses `frames` at their node poses into a TSDF and extracts the fragment's
// cloud (voxel-downsampled above max_cloud_points). frames[k] is node k's frame.
PointCloud fragment_cloud(std::span<const RgbdFrame* const> frames, const posegraph::PoseGraph& graph,
                          const PinholeCamera& camera, const HifiOptions& options);

}  // namespace objscan::hifi
