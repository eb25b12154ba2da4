#include "objscan/eval/trajectory_eval.h"

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan::eval {

namespace {

// "N poses, stamps a .. b s" (or indices) for an error message.
std::string describe(const Trajectory& t, Association a) {
  if (t.empty()) return "no poses";
  if (a == Association::kIndex)
    return fmt::format("{} poses, indices {} .. {}", t.size(), t.front().index, t.back().index);
  return fmt::format("{} poses, stamps {:.6f} .. {:.6f} s", t.size(), t.front().timestamp_s,
                     t.back().timestamp_s);
}

[[noreturn]] void no_common_poses(const Trajectory& gt, const Trajectory& est, const TrajectoryEvalOptions& o,
                                  Association used) {
  std::string how = used == Association::kIndex
                        ? std::string("by frame index")
                        : fmt::format("within {} s (offset {} s)", o.association.max_difference_s,
                                      o.association.offset_s);
  throw InvalidArgument(fmt::format("no poses in common {}: ground truth has {}, estimate has {}", how,
                                    describe(gt, used), describe(est, used)));
}

MatchedFrames matched_frames(const Trajectory& gt, const Trajectory& est, const std::vector<PosePair>& pairs) {
  MatchedFrames m;
  m.gt_first = gt[pairs.front().gt].index;
  m.gt_last = gt[pairs.back().gt].index;
  m.est_first = est[pairs.front().est].index;
  m.est_last = est[pairs.back().est].index;
  for (const PosePair& p : pairs) m.same_index += gt[p.gt].index == est[p.est].index;
  return m;
}

}  // namespace

void TrajectoryEvalOptions::check() const {
  association.check();
  rpe.check();
}

TrajectoryEvaluation evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                         const TrajectoryEvalOptions& o) {
  o.check();
  TrajectoryEvaluation r;
  r.options = o;
  r.gt_poses = gt.size();
  r.est_poses = est.size();
  r.association_used = resolve_association(gt, est, o.association.method);
  r.pairs = associate(gt, est, o.association);
  if (r.pairs.empty()) no_common_poses(gt, est, o, r.association_used);
  r.matched_frames = matched_frames(gt, est, r.pairs);

  std::vector<Eigen::Vector3d> gt_pos, est_pos;
  for (const PosePair& p : r.pairs) {
    gt_pos.push_back(gt[p.gt].world_from_camera.translation());
    est_pos.push_back(est[p.est].world_from_camera.translation());
  }
  r.gt_from_est = align_positions(gt_pos, est_pos, o.alignment);
  for (std::size_t k = 0; k < r.pairs.size(); ++k)
    r.ate_errors_m.push_back((gt_pos[k] - r.gt_from_est * est_pos[k]).norm());
  r.ate_m = compute_stats(r.ate_errors_m);

  // RPE on the aligned estimate: the rigid part cancels, the scale does not.
  std::vector<Pose> gt_poses, est_poses;
  std::vector<double> stamps;
  for (const PosePair& p : r.pairs) {
    gt_poses.push_back(gt[p.gt].world_from_camera);
    est_poses.push_back(r.gt_from_est.apply(est[p.est].world_from_camera));
    stamps.push_back(gt[p.gt].timestamp_s);
  }
  r.rpe = compute_rpe(gt_poses, est_poses, stamps, o.rpe);
  return r;
}

}  // namespace objscan::eval
