// k-d trees and feature matching against brute force: the trees store their
// points in leaf order internally, and must still answer in the caller's
// indices, exactly.
#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "objscan/registration/kdtree.h"
#include "objscan/registration/matching.h"

namespace objscan::registration {
namespace {

std::vector<Eigen::Vector3f> random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Eigen::Vector3f> p(n);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  return p;
}

// Brute-force nearest column of m to q: lowest index among equally near.
std::uint32_t brute_nearest(const Eigen::MatrixXf& m, const Eigen::VectorXf& q) {
  std::uint32_t best = 0;
  float bd = std::numeric_limits<float>::infinity();
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const float d = (m.col(j) - q).squaredNorm();
    if (d < bd) bd = d, best = static_cast<std::uint32_t>(j);
  }
  return best;
}

TEST(KdTree, OrderIsAPermutationAndQueriesAnswerInCallerIndices) {
  const auto p = random_points(3000, 1);
  const KdTree tree(p, 8);
  std::vector<std::uint32_t> order(tree.order().begin(), tree.order().end());
  std::sort(order.begin(), order.end());
  std::vector<std::uint32_t> iota(p.size());
  std::iota(iota.begin(), iota.end(), 0u);
  EXPECT_EQ(order, iota);
  const auto queries = random_points(200, 2);
  std::vector<std::uint32_t> idx;
  std::vector<float> d2;
  for (const auto& q : queries) {
    // Radius search (sorted) against brute force.
    std::vector<std::pair<float, std::uint32_t>> want;
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if ((p[j] - q).squaredNorm() <= 0.2f * 0.2f) want.push_back({(p[j] - q).squaredNorm(), j});
    std::sort(want.begin(), want.end());
    want.resize(std::min<std::size_t>(want.size(), 60));
    ASSERT_EQ(tree.hybrid(q, 0.2f, 60, idx, d2), static_cast<int>(want.size()));
    for (std::size_t k = 0; k < want.size(); ++k) EXPECT_EQ(idx[k], want[k].second);
    // Nearest within a radius, and whether there is one.
    float d = 0.0f;
    const int j = tree.nearest(q, 0.3f, &d);
    EXPECT_EQ(tree.any_within(q, 0.3f), j >= 0);
    EXPECT_EQ(tree.any_within(q, 0.2f), !want.empty());
    if (want.empty()) continue;
    ASSERT_EQ(j, static_cast<int>(want[0].second));
    EXPECT_FLOAT_EQ(d, want[0].first);
  }
  EXPECT_EQ(tree.nearest({5, 5, 5}, 0.1f, nullptr), -1);
  EXPECT_FALSE(tree.any_within({5, 5, 5}, 0.1f));
}

TEST(FeatureTree, NearestIsExactWithTiesToTheLowestIndex) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  Eigen::MatrixXf m(33, 1500);
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (int d = 0; d < 33; ++d) m(d, j) = u(rng);
  // Duplicated columns: the lower index must win.
  for (Eigen::Index j = 1000; j < 1100; ++j) m.col(j) = m.col(j - 1000);
  const FeatureTree tree(m);
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXf q(33);
    for (int d = 0; d < 33; ++d) q[d] = u(rng);
    if (k % 3 == 0) q = m.col(1000 + k % 100);  // exactly on a duplicated column
    const std::uint32_t want = brute_nearest(m, q);
    EXPECT_EQ(tree.nearest(q.data()), want) << "query " << k;
    // Seeded with any candidate (a far one, the answer's duplicate, the answer): the same answer.
    for (std::uint32_t hint : {static_cast<std::uint32_t>(k * 7 % 1500), (want + 1000) % 1500, want})
      EXPECT_EQ(tree.nearest(q.data(), hint), want) << "query " << k << " hint " << hint;
  }
}

TEST(MatchFeatures, MutualMatchesEqualBruteForce) {
  std::mt19937_64 rng(4);
  std::normal_distribution<float> g(0.0f, 1.0f);
  Eigen::MatrixXf a(33, 700), b(33, 900);
  for (Eigen::Index j = 0; j < b.cols(); ++j)
    for (int d = 0; d < 33; ++d) b(d, j) = 5.0f * g(rng) * static_cast<float>(33 - d) / 33.0f;
  for (Eigen::Index j = 0; j < a.cols(); ++j) a.col(j) = b.col(j) + 0.8f * Eigen::VectorXf::NullaryExpr(33, [&] { return g(rng); });
  const auto got = match_features(a, b, true);
  std::vector<Correspondence> want;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const std::uint32_t j = brute_nearest(b, a.col(i));
    if (brute_nearest(a, b.col(j)) == static_cast<std::uint32_t>(i)) want.push_back({static_cast<std::uint32_t>(i), j});
  }
  ASSERT_GT(want.size(), 100u);
  // The principal-axes rotation rounds distances: allow a near-tie or two to differ.
  std::size_t same = 0;
  for (const auto& c : got) same += std::count(want.begin(), want.end(), c);
  EXPECT_GE(same + 2, want.size());
  EXPECT_LE(got.size(), want.size() + 2);
}

}  // namespace
}  // namespace objscan::registration
