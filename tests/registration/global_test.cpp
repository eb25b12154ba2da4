// Global registration on partially overlapping noisy samples moved by a
// random rigid transform: RANSAC and FGR within 1 deg / 1 cm, then ICP
// within 0.1 deg / 2 mm; the same seed gives the same result on 1 or 2 threads.
#include <numbers>

#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/fgr.h"
#include "objscan/registration/fpfh.h"
#include "objscan/registration/icp.h"
#include "objscan/registration/ransac.h"
#include "reg_fixtures.h"

namespace objscan::registration {
namespace {

using objscan::testing::PoseNear;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kVoxel = 0.02;

struct Prepared {
  testing::CloudPair pair;
  PointCloud source, target;  // downsampled, with normals
  Eigen::MatrixXf fs, ft;
};

Prepared prepare(std::uint64_t seed) {
  Prepared p{testing::make_pair(seed), {}, {}, {}, {}};
  p.source = testing::prepared(p.pair.source, kVoxel, p.pair.source_view);
  p.target = testing::prepared(p.pair.target, kVoxel, p.pair.target_view);
  FpfhOptions fo;
  fo.radius = 5 * kVoxel;
  p.fs = compute_fpfh(p.source, fo);
  p.ft = compute_fpfh(p.target, fo);
  return p;
}

RansacOptions ransac_options(std::uint64_t seed) {
  RansacOptions o;
  o.max_correspondence_distance = 1.5 * kVoxel;
  o.seed = seed;
  return o;
}

// Point-to-plane ICP on the full-resolution clouds from a global estimate.
RegistrationResult refine(const Prepared& p, const Pose& init) {
  PointCloud target = testing::prepared(p.pair.target, 0.004, p.pair.target_view);
  IcpOptions io;
  io.max_correspondence_distance = 0.02;
  io.max_iterations = 60;
  return icp(voxel_downsample(p.pair.source, 0.004), target, init, io);
}

class GlobalRegistration : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(GlobalRegistration, RansacThenIcpRecoverTheMotion) {
  const Prepared p = prepare(GetParam());
  const RegistrationResult r = ransac_on_features(p.source, p.target, p.fs, p.ft, ransac_options(GetParam()));
  EXPECT_THAT(r.target_from_source, PoseNear(p.pair.target_from_source, 1.0 * kDeg, 0.01));
  EXPECT_GT(r.fitness, 0.2);
  const RegistrationResult f = refine(p, r.target_from_source);
  EXPECT_THAT(f.target_from_source, PoseNear(p.pair.target_from_source, 0.1 * kDeg, 0.002));
}

TEST_P(GlobalRegistration, FgrThenIcpRecoverTheMotion) {
  const Prepared p = prepare(GetParam());
  FgrOptions o;
  o.max_correspondence_distance = 1.5 * kVoxel;
  o.seed = GetParam();
  const RegistrationResult r = fgr_on_features(p.source, p.target, p.fs, p.ft, o);
  EXPECT_THAT(r.target_from_source, PoseNear(p.pair.target_from_source, 1.0 * kDeg, 0.01));
  const RegistrationResult f = refine(p, r.target_from_source);
  EXPECT_THAT(f.target_from_source, PoseNear(p.pair.target_from_source, 0.1 * kDeg, 0.002));
}

INSTANTIATE_TEST_SUITE_P(Seeds, GlobalRegistration, ::testing::Values(1, 2, 3));

TEST(GlobalRegistration, SameSeedSameResultOnAnyThreadCount) {
  const Prepared p = prepare(7);
  const auto run = [&](int threads, std::uint64_t seed) {
    ThreadLimit limit(threads);
    return std::pair{ransac_on_features(p.source, p.target, p.fs, p.ft, ransac_options(seed)),
                     fgr_on_features(p.source, p.target, p.fs, p.ft, FgrOptions{.seed = seed})};
  };
  const auto a = run(2, 5), b = run(1, 5), c = run(2, 5);
  for (const auto* x : {&b, &c}) {
    EXPECT_TRUE(a.first.target_from_source.matrix() == x->first.target_from_source.matrix());
    EXPECT_EQ(a.first.iterations, x->first.iterations);
    EXPECT_TRUE(a.second.target_from_source.matrix() == x->second.target_from_source.matrix());
  }
  // A different seed draws different hypotheses (the comparison above can
  // fail). Compared before the least-squares refit: from different winners
  // it can converge to the same fixed point (the same inlier set), bit for bit.
  RansacOptions o5 = ransac_options(5), o6 = ransac_options(6);
  o5.refine_iterations = o6.refine_iterations = 0;
  const RegistrationResult r5 = ransac_on_features(p.source, p.target, p.fs, p.ft, o5);
  const RegistrationResult r6 = ransac_on_features(p.source, p.target, p.fs, p.ft, o6);
  EXPECT_FALSE(r5.target_from_source.matrix() == r6.target_from_source.matrix());
  EXPECT_NE(a.first.iterations, run(2, 6).first.iterations);
}

TEST(GlobalRegistration, OptionsAreChecked) {
  RansacOptions o;
  o.ransac_n = 2;
  EXPECT_THROW(o.check(), InvalidArgument);
  FgrOptions f;
  f.division_factor = 1.0;
  EXPECT_THROW(f.check(), InvalidArgument);
}

}  // namespace
}  // namespace objscan::registration
