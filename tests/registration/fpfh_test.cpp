#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "objscan/registration/cloud_ops.h"
#include "objscan/registration/fpfh.h"
#include "objscan/registration/fpfh_math.h"
#include "reg_fixtures.h"

namespace objscan::registration {
namespace {

TEST(Fpfh, PairFeaturesOfAKnownConfiguration) {
  // p1 at the origin with normal z, p2 on the x axis with normal tilted about y.
  const double a = 0.3;
  const Eigen::Vector4d f = pair_features({0, 0, 0}, {0, 0, 1}, {0.5, 0, 0}, {std::sin(a), 0, std::cos(a)});
  // |a1| = 0 < |a2| = sin(a): the roles swap; u = n2, d = (-0.5, 0, 0), phi = -sin(a).
  EXPECT_NEAR(f[3], 0.5, 1e-12);
  EXPECT_NEAR(f[2], -std::sin(a), 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-12);           // v = d x u is along y, n1 has no y part
  EXPECT_NEAR(std::abs(f[0]), a, 1e-12);   // the angle between the normals about v
}

TEST(Fpfh, Atan2ApproxIsWithinAFloatUlpOfStdAtan2) {
  float worst = 0.0f;
  for (int i = 0; i < 4096; ++i) {
    const double a = -3.14159 + 6.28318 * i / 4095.0;
    for (float r : {1e-3f, 1.0f, 50.0f}) {
      const float y = r * static_cast<float>(std::sin(a)), x = r * static_cast<float>(std::cos(a));
      worst = std::max(worst, std::abs(atan2_approx(y, x) - static_cast<float>(std::atan2(double(y), double(x)))));
    }
  }
  EXPECT_LT(worst, 3e-7f);  // one float ulp at pi is 2.4e-7
  // Axes and signed zeros as std::atan2.
  for (float y : {0.0f, -0.0f, 1.0f, -1.0f})
    for (float x : {0.0f, -0.0f, 1.0f, -1.0f}) EXPECT_FLOAT_EQ(atan2_approx(y, x), std::atan2(y, x)) << y << " " << x;
}

TEST(Fpfh, FastPairBinsEqualTheDoublePrecisionBins) {
  // Random pairs; a pair whose double features lie within 1e-5 of a bin edge,
  // or whose roles tie within 1e-5, may differ (float rounding), all others must not.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  int compared = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d p1(g(rng), g(rng), g(rng)), p2 = p1 + 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const Eigen::Vector3d n1 = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d n2 = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3f p1f = p1.cast<float>(), p2f = p2.cast<float>(), n1f = n1.cast<float>(), n2f = n2.cast<float>();
    const Eigen::Vector4d f = pair_features(p1f.cast<double>(), n1f.cast<double>(), p2f.cast<double>(), n2f.cast<double>());
    const Eigen::Vector3d d = (p2f - p1f).cast<double>().normalized();
    const double tie = std::abs(std::abs(n1f.cast<double>().dot(d)) - std::abs(n2f.cast<double>().dot(d)));
    const auto near_edge = [](double x) { return std::abs(x - std::round(x)) < 1e-4; };
    if (tie < 1e-5 || near_edge(11 * (f[0] + std::numbers::pi) / (2 * std::numbers::pi)) ||
        near_edge(11 * (f[1] + 1) * 0.5) || near_edge(11 * (f[2] + 1) * 0.5))
      continue;
    ++compared;
    ASSERT_EQ(pair_bins_fast(p1f, n1f, p2f, n2f), pair_bins(f)) << "pair " << k;
  }
  EXPECT_GT(compared, 19000);
}

TEST(Fpfh, HistogramBlocksSumTo200AndAreRigidInvariant) {
  const auto pair = testing::make_pair(11, 20000);
  const PointCloud a = testing::prepared(pair.source, 0.02, pair.source_view);
  ASSERT_GT(a.points.size(), 1500u);
  FpfhOptions o;
  o.radius = 0.1;
  const Eigen::MatrixXf fa = compute_fpfh(a, o);
  ASSERT_EQ(fa.rows(), 33);
  ASSERT_EQ(fa.cols(), static_cast<Eigen::Index>(a.points.size()));
  // Each 11-bin block: 100 (own SPFH) + 100 (normalised neighbour sum).
  for (int blk = 0; blk < 3; ++blk) EXPECT_NEAR(fa.col(0).segment<11>(11 * blk).sum(), 200.0f, 1e-3f);
  // The same cloud moved rigidly (points and normals): the same features.
  std::mt19937_64 rng(12);
  const Pose T = objscan::testing::random_pose(rng, 3.0, 1.0);
  const Eigen::MatrixXf fb = compute_fpfh(transformed(a, T), o);
  // A point whose neighbour sits on the radius, or whose pair angle sits on a
  // bin edge, can flip with float rounding of the moved input: allow 0.5%.
  int bad = 0;
  for (Eigen::Index i = 0; i < fa.cols(); ++i)
    if ((fa.col(i) - fb.col(i)).cwiseAbs().maxCoeff() > 1e-4f) ++bad;
  EXPECT_LE(bad, fa.cols() / 200) << bad << " of " << fa.cols() << " features differ by more than 1e-4";
  // The comparison can fail: features of different points do differ.
  EXPECT_GT((fa.col(0) - fa.col(fa.cols() / 2)).cwiseAbs().maxCoeff(), 1.0f);
}

}  // namespace
}  // namespace objscan::registration
