#include "objscan/registration/matching.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <span>
#include <utility>

#include <Eigen/Eigenvalues>
#include <tbb/parallel_invoke.h>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/kdtree.h"

namespace objscan::registration {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// nearest[i] = the column of `tree` nearest to queries.col(i) (exact k-d
// tree search), the queries issued in `order`: similar features in a row
// walk the same branches (cache hits).
std::vector<std::uint32_t> nearest_columns(const FeatureTree& tree, const Eigen::MatrixXf& queries,
                                           std::span<const std::uint32_t> order) {
  std::vector<std::uint32_t> out(static_cast<std::size_t>(queries.cols()));
  parallel_for(0, static_cast<std::ptrdiff_t>(order.size()), [&](std::ptrdiff_t k) {
    const std::uint32_t i = order[static_cast<std::size_t>(k)];
    out[i] = tree.nearest(queries.col(i).data());
  }, 16);
  return out;
}

// Both feature sets in the principal axes of their union (an orthogonal map:
// distances are unchanged up to rounding). A k-d tree over ~8k points splits
// on only ~8 axes; in principal axes those carry most of the variance, so
// the search prunes far more (about 3x fewer distance evaluations here).
std::pair<Eigen::MatrixXf, Eigen::MatrixXf> principal_axes(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  const double n = static_cast<double>(a.cols() + b.cols());
  const Eigen::VectorXd mean = (a.cast<double>().rowwise().sum() + b.cast<double>().rowwise().sum()) / n;
  // The scatter in float (any orthonormal basis keeps distances; this one
  // need only be near the principal axes), solved in double.
  const Eigen::VectorXf mean_f = mean.cast<float>();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(a.rows(), a.rows());
  for (const Eigen::MatrixXf* m : {&a, &b}) {
    const Eigen::MatrixXf c = m->colwise() - mean_f;
    cov += (c * c.transpose()).cast<double>();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  // Eigenvalues ascending: reverse so that the largest-variance axis comes first.
  const Eigen::MatrixXf R = es.eigenvectors().rowwise().reverse().transpose().cast<float>();
  return {R * (a.colwise() - mean_f), R * (b.colwise() - mean_f)};
}

}  // namespace

std::vector<Correspondence> match_features(const Eigen::MatrixXf& source_features,
                                           const Eigen::MatrixXf& target_features, bool mutual,
                                           std::size_t min_mutual) {
  require(source_features.rows() == target_features.rows(), "match_features: feature sizes differ ({} vs {})",
          source_features.rows(), target_features.rows());
  std::vector<Correspondence> one_way;
  if (source_features.cols() == 0 || target_features.cols() == 0) return one_way;
  // Named references, not a structured binding: clang 14 cannot capture those in lambdas.
  const auto axes = principal_axes(source_features, target_features);
  const Eigen::MatrixXf& source_pa = axes.first;
  const Eigen::MatrixXf& target_pa = axes.second;
  std::unique_ptr<FeatureTree> source_tree, target_tree;
  tbb::parallel_invoke([&] { source_tree = std::make_unique<FeatureTree>(source_pa); },
                       [&] { target_tree = std::make_unique<FeatureTree>(target_pa); });
  const std::vector<std::uint32_t> s2t = nearest_columns(*target_tree, source_pa, source_tree->order());
  one_way.reserve(s2t.size());
  for (std::size_t i = 0; i < s2t.size(); ++i) one_way.push_back({static_cast<std::uint32_t>(i), s2t[i]});
  if (!mutual) return one_way;
  // The reverse search only for the targets some source point chose, in
  // the target tree's order, each seeded with its nearest chooser (usually
  // the answer: the search then only has to confirm it).
  const std::size_t nt = static_cast<std::size_t>(target_features.cols());
  std::vector<std::uint32_t> chooser(nt, kNone);
  std::vector<float> chooser_d2(nt, std::numeric_limits<float>::infinity());
  for (std::uint32_t i = 0; i < s2t.size(); ++i) {
    const std::uint32_t j = s2t[i];
    const float d2 = (source_pa.col(i) - target_pa.col(j)).squaredNorm();
    if (d2 < chooser_d2[j]) chooser_d2[j] = d2, chooser[j] = i;
  }
  std::vector<std::uint32_t> hit;
  for (auto j : target_tree->order())
    if (chooser[j] != kNone) hit.push_back(j);
  std::vector<std::uint32_t> t2s(nt, kNone);
  parallel_for(0, static_cast<std::ptrdiff_t>(hit.size()), [&](std::ptrdiff_t k) {
    const std::uint32_t j = hit[static_cast<std::size_t>(k)];
    t2s[j] = source_tree->nearest(target_pa.col(j).data(), chooser[j]);
  }, 16);
  std::vector<Correspondence> both;
  for (const auto& c : one_way)
    if (t2s[c.target] == c.source) both.push_back(c);
  return both.size() >= min_mutual ? both : one_way;
}

}  // namespace objscan::registration
