#include "objscan/eval/association.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "objscan/core/error.h"

namespace objscan::eval {

namespace {

// True if the stamps carry time: not all equal (formats without time write
// one constant, usually 0).
bool has_distinct_stamps(const Trajectory& t) {
  if (t.size() < 2) return true;
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i].timestamp_s != t[0].timestamp_s) return true;
  return false;
}

// True if every stamp is its pose's frame index: what formats without time
// (.log, pose folders) store as the stamp.
bool stamps_are_indices(const Trajectory& t) {
  return std::all_of(t.begin(), t.end(),
                     [](const StampedPose& p) { return p.timestamp_s == static_cast<double>(p.index); });
}


// Positions of t sorted by timestamp, one per distinct stamp: the last pose
// with that stamp, as a Python dict keyed by stamp keeps (associate.py's
// read_file_list).
std::vector<std::size_t> unique_by_stamp(const Trajectory& t) {
  std::vector<std::size_t> order(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return t[a].timestamp_s < t[b].timestamp_s; });
  std::vector<std::size_t> unique;
  for (std::size_t k = 0; k < order.size(); ++k)
    if (k + 1 == order.size() || t[order[k + 1]].timestamp_s != t[order[k]].timestamp_s)
      unique.push_back(order[k]);
  return unique;
}

std::vector<PosePair> associate_by_stamp(const Trajectory& gt, const Trajectory& est,
                                         const AssociationOptions& o) {
  // Candidates (difference, gt stamp, est stamp, gt, est), as associate.py's
  // sorted list of (diff, a, b) tuples.
  using Candidate = std::tuple<double, double, double, std::size_t, std::size_t>;
  std::vector<Candidate> candidates;
  const std::vector<std::size_t> gt_order = unique_by_stamp(gt);
  std::vector<double> gt_stamps;
  for (std::size_t i : gt_order) gt_stamps.push_back(gt[i].timestamp_s);
  for (std::size_t e : unique_by_stamp(est)) {
    const double t = est[e].timestamp_s + o.offset_s;
    auto it = std::lower_bound(gt_stamps.begin(), gt_stamps.end(), t - o.max_difference_s);
    for (; it != gt_stamps.end() && *it < t + o.max_difference_s; ++it) {
      const double diff = std::abs(*it - t);
      if (diff < o.max_difference_s) {
        const std::size_t g = gt_order[static_cast<std::size_t>(it - gt_stamps.begin())];
        candidates.emplace_back(diff, gt[g].timestamp_s, est[e].timestamp_s, g, e);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> gt_used(gt.size()), est_used(est.size());
  std::vector<PosePair> pairs;
  for (const auto& [diff, ts_gt, ts_est, g, e] : candidates) {
    if (gt_used[g] || est_used[e]) continue;
    gt_used[g] = est_used[e] = true;
    pairs.push_back({g, e});
  }
  std::sort(pairs.begin(), pairs.end(), [&](const PosePair& a, const PosePair& b) {
    return gt[a.gt].timestamp_s < gt[b.gt].timestamp_s;
  });
  return pairs;
}

std::vector<PosePair> associate_by_index(const Trajectory& gt, const Trajectory& est) {
  std::map<std::int64_t, std::size_t> est_by_index;
  for (std::size_t e = 0; e < est.size(); ++e) est_by_index.emplace(est[e].index, e);  // first wins
  std::map<std::int64_t, PosePair> by_index;
  for (std::size_t g = 0; g < gt.size(); ++g) {
    const auto it = est_by_index.find(gt[g].index);
    if (it != est_by_index.end()) by_index.emplace(gt[g].index, PosePair{g, it->second});
  }
  std::vector<PosePair> pairs;
  for (const auto& [index, pair] : by_index) pairs.push_back(pair);
  return pairs;
}

}  // namespace

bool has_time(const Trajectory& t) { return has_distinct_stamps(t) && !stamps_are_indices(t); }

void AssociationOptions::check() const {
  require(std::isfinite(max_difference_s) && max_difference_s > 0,
          "association: max_difference_s must be > 0 (got {})", max_difference_s);
  require(std::isfinite(offset_s), "association: offset_s must be finite");
}

Association resolve_association(const Trajectory& gt, const Trajectory& est, Association method) {
  if (method != Association::kAuto) return method;
  return has_time(gt) && has_time(est) ? Association::kTimestamp : Association::kIndex;
}

std::vector<PosePair> associate(const Trajectory& gt, const Trajectory& est, const AssociationOptions& o) {
  o.check();
  if (resolve_association(gt, est, o.method) == Association::kIndex) return associate_by_index(gt, est);
  return associate_by_stamp(gt, est, o);
}

}  // namespace objscan::eval
