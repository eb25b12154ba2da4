// Trajectory accuracy with the conventions of the TUM RGB-D benchmark
// (Sturm et al., IROS 2012; evaluate_ate.py and evaluate_rpe.py):
//   1. associate gt and estimate (TUM's timestamp rule, or frame index),
//   2. align the estimate's positions to the ground truth (Horn/Umeyama,
//      se3 by default, sim3 for monocular estimates, or none),
//   3. ATE: |gt_k - T est_k| over matched poses; RPE over a fixed delta.
#pragma once

#include <vector>

#include "objscan/core/trajectory.h"
#include "objscan/eval/alignment.h"
#include "objscan/eval/association.h"
#include "objscan/eval/rpe.h"
#include "objscan/eval/stats.h"

namespace objscan::eval {

struct TrajectoryEvalOptions {
  AssociationOptions association;       // pairing of poses (TUM: 0.02 s, offset 0)
  Alignment alignment = Alignment::kSe3;  // TUM evaluate_ate.py aligns rigidly
  RpeOptions rpe;                       // RPE delta (TUM: 1 s)
  void check() const;
};

// Which frames the pairs compare: the frame numbers (StampedPose::index) of
// the first and last matched pose of each trajectory, and how many pairs
// join poses of the same number (all of them when both sides carry the
// scan's frame numbers and the association is right).
struct MatchedFrames {
  std::int64_t gt_first = 0, gt_last = 0;
  std::int64_t est_first = 0, est_last = 0;
  std::size_t same_index = 0;
};

struct TrajectoryEvaluation {
  TrajectoryEvalOptions options;     // as given
  Association association_used = Association::kTimestamp;  // kAuto resolved
  std::size_t gt_poses = 0;          // poses in the ground truth
  std::size_t est_poses = 0;         // poses in the estimate
  std::vector<PosePair> pairs;       // matched poses, in time order
  MatchedFrames matched_frames;      // their frame numbers
  Sim3 gt_from_est;                  // the alignment applied to the estimate
  ErrorStats ate_m;                  // absolute trajectory error (translation), metres
  std::vector<double> ate_errors_m;  // per pair, same order as pairs
  RpeResult rpe;                     // relative pose error at options.rpe.delta
};

// Evaluates `est` against `gt`. Throws InvalidArgument (with the time
// ranges of both) if no poses are in common, or if too few are for the
// alignment.
TrajectoryEvaluation evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& options = {});

}  // namespace objscan::eval
