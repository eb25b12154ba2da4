// Keyframe loop closures inside a fragment (Open3D make_fragments.py:
// "keyframe loop closure"; Choi, Zhou, Koltun 2015 sec. 3): each pair of
// keyframes (a, b) is aligned frame to frame by the hybrid odometry from the
// tracker's relative pose; an estimate that tracking::validate accepts (over
// the b - a frames between them, with ICP agreement of at least
// min_loop_agreement) and that corrects the tracker by less than
// max_loop_correction becomes an uncertain edge a <- b.
#pragma once

#include <cstddef>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/hifi/options.h"
#include "objscan/odometry/odometry.h"
#include "objscan/posegraph/pose_graph.h"

namespace objscan::hifi {

struct Keyframe {
  std::size_t node = 0;            // its node in the fragment graph
  std::int64_t index = 0;          // RgbdFrame::index (frames between keyframes = index difference)
  double timestamp_s = 0.0;        // RgbdFrame::timestamp_s
  odometry::PreparedFrame prepared;
};

// Preprocesses and prepares a frame as the tracker does.
Keyframe make_keyframe(const RgbdFrame& frame, std::size_t node, const PinholeCamera& camera,
                       const tracking::TrackerOptions& options);

struct LoopClosures {
  std::size_t tried = 0;
  std::vector<posegraph::PoseGraphEdge> edges;  // accepted, uncertain; in pair order
};

// Aligns every keyframe pair; poses: fragment_from_frame per node (the tracker's).
// Pairs run in parallel, results in pair order (deterministic).
LoopClosures find_loop_closures(const std::vector<Keyframe>& keyframes, const std::vector<Pose>& poses,
                                const HifiOptions& options);

}  // namespace objscan::hifi
