// Pairing the poses of a ground-truth and an estimated trajectory.
//
// By timestamp, TUM's rule (associate.py of the TUM RGB-D benchmark,
// Sturm et al. IROS 2012): every pair whose stamps differ by less than
// max_difference (after adding offset to the estimate's stamps) is a
// candidate; candidates are taken in order of increasing difference, each
// pose used at most once. Defaults are TUM's: 0.02 s and offset 0. Of poses
// sharing a stamp only the last counts (associate.py reads files into a
// dict keyed by stamp).
//
// By index: poses with equal StampedPose::index are paired (formats without
// timestamps: .log, 7-Scenes pose files).
#pragma once

#include <cstddef>
#include <vector>

#include "objscan/core/trajectory.h"

namespace objscan::eval {

enum class Association {
  kAuto,       // timestamps, unless a trajectory has no time (stamps all equal, or its frame indices, as .log): indices
  kTimestamp,  // TUM's nearest-stamp rule
  kIndex,      // equal frame index
};

struct AssociationOptions {
  Association method = Association::kAuto;  // how poses are paired
  double max_difference_s = 0.02;  // TUM associate.py --max_difference default
  double offset_s = 0.0;           // added to estimate stamps (TUM --offset)
  // Throws InvalidArgument unless max_difference_s > 0 and both are finite.
  void check() const;
};

// One pair: positions into the gt and est trajectories.
struct PosePair {
  std::size_t gt = 0;
  std::size_t est = 0;
};

// The pairs, sorted by ground-truth time (or index). Empty if nothing matches.
std::vector<PosePair> associate(const Trajectory& gt, const Trajectory& est,
                                const AssociationOptions& options = {});

// True if the stamps of `t` are capture times that the TUM rule can pair:
// not all equal, and not the poses' frame numbers (what formats without time
// store as the stamp: .log, pose folders, objscan's TUM output of such scans).
bool has_time(const Trajectory& t);

// The method kAuto resolves to for these trajectories.
Association resolve_association(const Trajectory& gt, const Trajectory& est, Association method);

}  // namespace objscan::eval
