#include "objscan/registration/ransac.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <span>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/evaluate.h"
#include "objscan/registration/kdtree.h"
#include "objscan/registration/matching.h"
#include "objscan/registration/ransac_checks.h"

namespace objscan::registration {

namespace {

// Leaf size of the target tree: scoring asks only whether (or which) point
// lies within a small radius, where small leaves prune best.
constexpr int kScoringLeafSize = 8;

// One scored hypothesis of a batch.
struct Hypothesis {
  bool valid = false;       // passed the checkers and was not pruned by the bound
  bool rmse_known = false;  // result.inlier_rmse computed (else only the inlier count)
  RegistrationResult result;
};

// Fitness of T over the source points (in a spatially coherent order, so
// that consecutive queries walk the same branches of the target tree),
// giving up (valid = false) once `need` inliers are out of reach. Without
// `rmse`, an inlier only needs some target point within max_d (the search
// stops at the first): the count is the same, the RMSE is left unknown.
Hypothesis score(std::span<const Eigen::Vector3f> source, const KdTree& tree, const Pose& T, double max_d,
                 std::size_t need, bool rmse) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const auto r = static_cast<float>(max_d);
  const std::size_t n = source.size();
  std::size_t inliers = 0;
  double sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (inliers + (n - i) < need) return {};
    const Eigen::Vector3f q = R * source[i] + t;
    float d2 = 0.0f;
    if (rmse ? tree.nearest(q, r, &d2) >= 0 : tree.any_within(q, r)) {
      ++inliers;
      sse += d2;
    }
  }
  Hypothesis h;
  h.valid = true;
  h.rmse_known = rmse;
  h.result.target_from_source = T;
  h.result.inliers = inliers;
  h.result.fitness = n ? static_cast<double>(inliers) / static_cast<double>(n) : 0.0;
  h.result.inlier_rmse = inliers ? std::sqrt(sse / static_cast<double>(inliers)) : 0.0;
  return h;
}

// The points of the source in the k-d tree's leaf order.
std::vector<Eigen::Vector3f> in_leaf_order(const PointCloud& cloud) {
  const KdTree tree(cloud.points);
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.points.size());
  for (auto i : tree.order()) out.push_back(cloud.points[i]);
  return out;
}

template <int N>
Hypothesis try_sample(const PointCloud& source, const PointCloud& target, std::span<const Eigen::Vector3f> ordered,
                      const KdTree& tree, const std::vector<Correspondence>& corres, const std::uint32_t* pick,
                      const RansacOptions& o, std::size_t need) {
  Eigen::Matrix<double, 3, N> s, t;
  for (int k = 0; k < N; ++k) {
    const Correspondence& c = corres[pick[k]];
    s.col(k) = source.points[c.source].cast<double>();
    t.col(k) = target.points[c.target].cast<double>();
  }
  if (o.edge_length_similarity > 0.0 && !edge_lengths_similar<N>(s, t, o.edge_length_similarity)) return {};
  const Pose T = fit_rigid(s, t);
  if (!T.matrix().allFinite()) return {};
  if (o.distance_check && !distances_within<N>(s, t, T, o.max_correspondence_distance)) return {};
  if (o.normal_angle_rad > 0.0) {
    Eigen::Matrix<double, 3, N> ns, nt;
    for (int k = 0; k < N; ++k) {
      ns.col(k) = source.normals[corres[pick[k]].source].cast<double>();
      nt.col(k) = target.normals[corres[pick[k]].target].cast<double>();
    }
    if (!normals_agree<N>(ns, nt, T, std::cos(o.normal_angle_rad))) return {};
  }
  return score(ordered, tree, T, o.max_correspondence_distance, need, false);
}

// Correspondences within max_d under T.
std::vector<std::uint32_t> inlier_correspondences(const PointCloud& source, const PointCloud& target,
                                                  const std::vector<Correspondence>& corres, const Pose& T, double max_d) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t k = 0; k < corres.size(); ++k)
    if ((T * source.points[corres[k].source].cast<double>() - target.points[corres[k].target].cast<double>()).squaredNorm() <
        max_d * max_d)
      out.push_back(k);
  return out;
}

// Least-squares refits of best on its inlier correspondences (the final
// re-estimation from all inliers of Fischler and Bolles); a refit that loses
// more than 5% of the fitness is rejected (a guard; the fitness is flat
// within a few degrees, so it cannot rank refits finely).
RegistrationResult refine(const PointCloud& source, const PointCloud& target, std::span<const Eigen::Vector3f> ordered,
                          const KdTree& tree, const std::vector<Correspondence>& corres, RegistrationResult best,
                          const RansacOptions& o) {
  for (int it = 0; it < o.refine_iterations; ++it) {
    const auto in = inlier_correspondences(source, target, corres, best.target_from_source, o.max_correspondence_distance);
    if (in.size() < 3) break;
    Eigen::Matrix3Xd s(3, in.size()), t(3, in.size());
    for (std::size_t k = 0; k < in.size(); ++k) {
      s.col(static_cast<Eigen::Index>(k)) = source.points[corres[in[k]].source].cast<double>();
      t.col(static_cast<Eigen::Index>(k)) = target.points[corres[in[k]].target].cast<double>();
    }
    const Hypothesis h = score(ordered, tree, fit_rigid(s, t), o.max_correspondence_distance, 0, true);
    if (!h.valid || h.result.fitness < 0.95 * best.fitness) break;
    const bool same = h.result.target_from_source.isApprox(best.target_from_source, 1e-12);
    best = h.result;
    if (same) break;
  }
  return best;
}

}  // namespace

void RansacOptions::check() const {
  require(max_correspondence_distance > 0.0, "RansacOptions.max_correspondence_distance must be > 0, got {}",
          max_correspondence_distance);
  require(ransac_n == 3 || ransac_n == 4, "RansacOptions.ransac_n must be 3 or 4, got {}", ransac_n);
  require(edge_length_similarity >= 0.0 && edge_length_similarity <= 1.0,
          "RansacOptions.edge_length_similarity must be in [0, 1], got {}", edge_length_similarity);
  require(normal_angle_rad >= 0.0 && normal_angle_rad <= 3.15, "RansacOptions.normal_angle_rad must be in [0, pi], got {}",
          normal_angle_rad);
  require(max_iterations >= 1, "RansacOptions.max_iterations must be >= 1, got {}", max_iterations);
  require(confidence > 0.0 && confidence < 1.0, "RansacOptions.confidence must be in (0, 1), got {}", confidence);
  require(refine_iterations >= 0, "RansacOptions.refine_iterations must be >= 0, got {}", refine_iterations);
  require(batch >= 1, "RansacOptions.batch must be >= 1, got {}", batch);
}

RegistrationResult ransac_on_correspondences(const PointCloud& source, const PointCloud& target,
                                             const std::vector<Correspondence>& corres, const RansacOptions& o) {
  o.check();
  require(o.normal_angle_rad == 0.0 || (source.has_normals() && target.has_normals()),
          "ransac: the normal checker needs normals on both clouds");
  RegistrationResult best;
  if (corres.size() < static_cast<std::size_t>(o.ransac_n)) return best;
  for (const auto& c : corres)
    require(c.source < source.points.size() && c.target < target.points.size(), "ransac: correspondence out of range");
  const KdTree tree(target.points, kScoringLeafSize);
  const std::vector<Eigen::Vector3f> ordered = in_leaf_order(source);
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(corres.size() - 1));
  const int n = o.ransac_n;
  long long est_k = o.max_iterations;
  long long drawn = 0;
  std::vector<std::uint32_t> picks;
  std::vector<Hypothesis> hyp;
  // RegistrationResult::better_than (fitness, then RMSE), the RMSEs
  // computed only when the inlier counts tie (rare).
  bool best_rmse_known = true;
  const auto with_rmse = [&](const Pose& T) {
    return score(ordered, tree, T, o.max_correspondence_distance, 0, true).result;
  };
  const auto better = [&](Hypothesis& h) {
    if (h.result.inliers != best.inliers) return h.result.inliers > best.inliers;
    if (!best_rmse_known) best = with_rmse(best.target_from_source), best_rmse_known = true;
    if (!h.rmse_known) h.result = with_rmse(h.result.target_from_source), h.rmse_known = true;
    return h.result.better_than(best);
  };
  while (drawn < est_k) {
    // Batches grow 16, 32, ... up to o.batch: early on the best is weak and
    // the bound prunes little, so small batches waste fewer full scorings.
    const long long b = std::min<long long>({o.batch, std::max<long long>(16, drawn), est_k - drawn});
    picks.resize(static_cast<std::size_t>(b * n));
    for (auto& p : picks) p = pick(rng);
    hyp.assign(static_cast<std::size_t>(b), Hypothesis{});
    const std::size_t need = best.inliers;
    parallel_for(0, b, [&](std::ptrdiff_t k) {
      const std::uint32_t* s = picks.data() + k * n;
      hyp[static_cast<std::size_t>(k)] = n == 3 ? try_sample<3>(source, target, ordered, tree, corres, s, o, need)
                                                : try_sample<4>(source, target, ordered, tree, corres, s, o, need);
    });
    // In draw order, as the sequential loop would (Open3D's est_k update).
    for (long long k = 0; k < b && drawn + k < est_k; ++k) {
      Hypothesis& h = hyp[static_cast<std::size_t>(k)];
      if (!h.valid || !better(h)) continue;
      best = h.result;
      best_rmse_known = h.rmse_known;
      const double w = o.open3d_termination
                           ? best.fitness
                           : static_cast<double>(inlier_correspondences(source, target, corres, best.target_from_source,
                                                                        o.max_correspondence_distance)
                                                     .size()) /
                                 static_cast<double>(corres.size());
      if (w <= 0.0) continue;  // no bound from a hypothesis without inlier correspondences
      const double wn = std::pow(std::min(w, 1.0), n);
      const double est = wn >= 1.0 ? 0.0 : std::log(1.0 - o.confidence) / std::log(1.0 - wn);
      if (est < static_cast<double>(est_k)) est_k = std::max<long long>(drawn + k + 1, static_cast<long long>(std::ceil(est)));
    }
    drawn += b;
  }
  const int drawn_total = static_cast<int>(std::min(drawn, est_k));
  if (!best_rmse_known) best = with_rmse(best.target_from_source);
  if (best.inliers > 0) best = refine(source, target, ordered, tree, corres, best, o);
  best.iterations = drawn_total;
  return best;
}

RegistrationResult ransac_on_features(const PointCloud& source, const PointCloud& target,
                                      const Eigen::MatrixXf& source_features, const Eigen::MatrixXf& target_features,
                                      const RansacOptions& o) {
  o.check();
  require(source_features.cols() == static_cast<Eigen::Index>(source.points.size()) &&
              target_features.cols() == static_cast<Eigen::Index>(target.points.size()),
          "ransac_on_features: one feature column per point needed");
  const auto corres = match_features(source_features, target_features, o.mutual_filter,
                                     static_cast<std::size_t>(3 * o.ransac_n));
  return ransac_on_correspondences(source, target, corres, o);
}

}  // namespace objscan::registration
