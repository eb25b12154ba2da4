// Helpers of the tracking tests: run the tracker over a synthetic sequence
// rendered in process, and measure the result against its ground truth.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "objscan/core/trajectory.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/synth/noise.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "objscan/tracking/tracker.h"

namespace objscan::tracking::testing {

// The 640x480 configuration one octave down, for 320x240 test sequences:
// the pyramid, ICP / photometric levels and the model resolution all shift
// one level, so the tracker sees what it sees at 640x480 at half the cost.
inline TrackerOptions half_resolution_options(odometry::Method method = odometry::Method::kHybrid) {
  TrackerOptions o;
  o.odometry.method = method;
  o.odometry.num_levels = 3;
  o.odometry.iterations = {6, 8, 10};
  o.odometry.icp_finest_level = 0;
  o.odometry.rgbd_finest_level = 0;
  o.model_scale = 1.0;
  o.tsdf.voxel_size_m = 0.008;
  return o;
}

struct SynthRun {
  Trajectory gt;                    // ground truth of every frame (world of the scene)
  Trajectory est;                   // the tracker's accepted poses (world = first camera)
  std::optional<LossInfo> loss;     // if lost
  std::size_t frames = 0;           // frames given to the tracker
  std::size_t rejected = 0;         // frames that failed validation
  std::vector<std::pair<std::int64_t, LossReason>> rejections;  // which, and why
};

// Called with each rendered frame before it is tracked (to corrupt some).
using FrameHook = std::function<void(std::size_t i, RgbdFrame& frame, const synth::SequenceRenderer& renderer)>;

// Renders `path_name` through `scene_name` at 320x240 (the PrimeSense
// camera scaled by `resolution`) and tracks it.
inline SynthRun run_synth(const std::string& scene_name, const std::string& path_name, const synth::PathOptions& path,
                          const synth::NoiseOptions& noise, const TrackerOptions& options, std::uint64_t seed = 1,
                          const FrameHook& hook = {}, double resolution = 0.5) {
  const PinholeCamera camera = PinholeCamera::primesense().scaled(resolution);
  synth::SequenceRenderer renderer(synth::make_scene(scene_name), synth::make_path(path_name, path), camera, noise, {},
                                   seed);
  Tracker tracker(camera, options);
  SynthRun run;
  run.gt = renderer.path();
  RgbdFrame frame;
  synth::RenderBuffers scratch;
  for (std::size_t i = 0; i < renderer.size(); ++i) {
    renderer.render(i, frame, scratch);
    if (hook) hook(i, frame, renderer);
    const FrameReport& r = tracker.track(frame);
    ++run.frames;
    if (!r.accepted) {
      ++run.rejected;
      run.rejections.emplace_back(r.index, r.verdict.reason);
    }
    if (r.state == TrackState::kLost) break;
  }
  run.est = tracker.trajectory();
  run.loss = tracker.loss();
  return run;
}

// ATE RMSE (TUM: se3-aligned positions, by frame index), metres.
inline double ate_rmse(const Trajectory& gt, const Trajectory& est) {
  eval::TrajectoryEvalOptions o;
  o.association.method = eval::Association::kIndex;
  return eval::evaluate_trajectory(gt, est, o).ate_m.rmse;
}

// The true error of the estimate at each frame: the estimate (world = first
// camera) against gt_0^-1 gt_k, translation in metres; the first frame whose
// error exceeds `threshold_m`, or nullopt.
inline std::optional<std::int64_t> first_frame_off_by(const Trajectory& gt, const Trajectory& est, double threshold_m) {
  const Pose gt0_inv = gt.front().world_from_camera.inverse();
  for (const StampedPose& p : est) {
    const Pose truth = gt0_inv * gt[static_cast<std::size_t>(p.index)].world_from_camera;
    if (translation_distance(truth, p.world_from_camera) > threshold_m) return p.index;
  }
  return std::nullopt;
}

}  // namespace objscan::tracking::testing
