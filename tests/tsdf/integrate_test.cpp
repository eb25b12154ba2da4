// Integration against an analytic scene (exact depth, exact signed distance).
// Tolerances are in voxels (voxblox style).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "objscan/tsdf/cpu_features.h"
#include "objscan/tsdf/integrate_kernel.h"
#include "objscan/tsdf/pixel_prep.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {
namespace {

using testing::AnalyticScene;

const double kVoxel = TsdfOptions{}.voxel_size_m;

// Every observed voxel: its centre in the world and its state.
template <typename Fn>
void for_each_observed_voxel(const TsdfVolume& v, Fn&& fn) {
  for (std::int32_t b = 0; b < static_cast<std::int32_t>(v.pool().size()); ++b) {
    const VoxelBlock& blk = v.pool().block(b);
    const Eigen::Vector3i origin = v.pool().coords(b) * kBlockSide;
    for (int z = 0; z < kBlockSide; ++z)
      for (int y = 0; y < kBlockSide; ++y)
        for (int x = 0; x < kBlockSide; ++x) {
          const int i = voxel_index(x, y, z);
          if (blk.weight[i] <= 0) continue;
          const Eigen::Vector3d p = (origin + Eigen::Vector3i(x, y, z)).cast<double>() * v.options().voxel_size_m;
          fn(p, tsdf_value(blk.tsdf[i]) * static_cast<float>(v.options().sdf_trunc_m), blk, i);
        }
  }
}

class IntegrateBall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new AnalyticScene(testing::ball_on_floor());
    volume_ = new TsdfVolume();
    testing::fuse(*volume_, *scene_, testing::test_camera(), testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 24));
  }
  static void TearDownTestSuite() {
    delete volume_;
    delete scene_;
  }
  static AnalyticScene* scene_;
  static TsdfVolume* volume_;
};
AnalyticScene* IntegrateBall::scene_ = nullptr;
TsdfVolume* IntegrateBall::volume_ = nullptr;

// Voxels within one voxel of the surface, where that surface was seen: the
// fused distance is the true one. (Surface never seen, such as the ball's
// underside, only gets grazing free-space rays: its sign is right, not its size.)
TEST_F(IntegrateBall, TsdfNearTheSurfaceMatchesTheTrueDistanceWithinHalfAVoxel) {
  std::vector<double> frontal, any;  // |tsdf - sdf| / voxel, seen within 70 degrees / at all
  double sum_sq = 0;
  const auto poses = testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 24);
  for_each_observed_voxel(*volume_, [&](const Eigen::Vector3d& p, float sdf_m, const VoxelBlock&, int) {
    const double truth = scene_->sdf(p);
    if (std::abs(truth) >= kVoxel) return;
    const double cos = testing::best_view_cosine(*scene_, testing::test_camera(), poses, p - truth * scene_->normal(p));
    const double e = std::abs(sdf_m - truth) / kVoxel;
    if (cos > std::cos(70.0 * M_PI / 180.0)) frontal.push_back(e);
    if (cos > 0) {
      any.push_back(e);
      sum_sq += e * e;
    }
  });
  ASSERT_GT(frontal.size(), 50000u);
  std::sort(frontal.begin(), frontal.end());
  EXPECT_LT(frontal[frontal.size() * 99 / 100], 0.5) << "99th percentile, voxels";
  EXPECT_LT(frontal.back(), 1.0) << "max, voxels";
  // Surface seen at any angle, grazing floor 2.5 m away included.
  EXPECT_LT(std::sqrt(sum_sq / static_cast<double>(any.size())), 0.3) << "RMS, voxels";
}

TEST_F(IntegrateBall, ColourNearTheSurfaceIsTheSurfaceColour) {
  double sum = 0;
  int n = 0;
  for_each_observed_voxel(*volume_, [&](const Eigen::Vector3d& p, float, const VoxelBlock& b, int i) {
    if (std::abs(scene_->sdf(p)) > 0.5 * kVoxel) return;
    const Rgb8 c = AnalyticScene::color(p);
    sum += (std::abs(b.r[i] - c.r) + std::abs(b.g[i] - c.g) + std::abs(b.b[i] - c.b)) / 3.0;
    ++n;
  });
  ASSERT_GT(n, 1000);
  // The pattern changes by ~4 levels per voxel: a few levels of error.
  EXPECT_LT(sum / n, 4.0);
}

// The read-back API: trilinear sdf_at() and voxel() agree with the scene.
TEST_F(IntegrateBall, SdfAtAndVoxelReadTheField) {
  const Eigen::Vector3d c = scene_->spheres[0].center;
  int checked = 0;
  for (double az = 0.1; az < 6.2; az += 0.5) {
    // Points 1.3 voxels outside and inside the top half of the ball, seen by the orbit.
    const Eigen::Vector3d dir(std::cos(az) * 0.8, std::sin(az) * 0.8, 0.6);
    for (const double off : {1.3 * kVoxel, -1.3 * kVoxel}) {
      const Eigen::Vector3d p = c + (scene_->spheres[0].radius_m + off) * dir.normalized();
      const auto sdf = volume_->sdf_at(p.cast<float>());
      ASSERT_TRUE(sdf.has_value()) << p.transpose();
      EXPECT_NEAR(*sdf, scene_->sdf(p), 0.5 * kVoxel);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 26);
  EXPECT_FALSE(volume_->sdf_at(Eigen::Vector3f(5.0f, 5.0f, 5.0f)).has_value());
  const Eigen::Vector3i g = ((c + Eigen::Vector3d(0, 0, 0.2)) / kVoxel).array().round().cast<int>();
  const auto v = volume_->voxel(g);
  ASSERT_TRUE(v.has_value());
  EXPECT_GT(v->weight, 0.0f);
  EXPECT_NEAR(v->sdf_m, scene_->sdf(g.cast<double>() * kVoxel), 0.5 * kVoxel);
  EXPECT_FALSE(volume_->voxel(Eigen::Vector3i(100000, 0, 0)).has_value());
}

TEST_F(IntegrateBall, ReintegratingASeenFrameAllocatesNothing) {
  const PinholeCamera cam = testing::test_camera();
  const Pose pose = testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 24)[5];
  const RgbdFrame frame = scene_->render(cam, pose);
  TsdfVolume v;
  v.integrate(frame, cam, pose);
  v.integrate(frame, cam, pose);  // the work buffers reach their size
  const std::size_t blocks = v.num_blocks(), bytes = v.memory_bytes();
  const IntegrateStats s = v.integrate(frame, cam, pose);
  EXPECT_EQ(s.blocks_allocated, 0u);
  EXPECT_EQ(s.blocks_touched, blocks);
  EXPECT_EQ(v.num_blocks(), blocks);
  EXPECT_EQ(v.memory_bytes(), bytes);
}

// The same frames through both kernels give bit-identical voxels.
TEST(Integrate, Avx2KernelMatchesTheScalarKernel) {
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  const AnalyticScene scene = testing::ball_on_floor();
  const PinholeCamera cam = testing::test_camera();
  const auto poses = testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 4);
  TsdfVolume v;
  testing::fuse(v, scene, cam, poses);  // allocates the blocks
  const RgbdFrame frame = scene.render(cam, poses[1]);
  const TsdfOptions o;
  detail::PixelPrep prep;
  prep.compute(frame.depth_m, frame.color, cam, {true, true, static_cast<float>(o.sdf_trunc_m), 0.1f, 3.0f});
  const detail::IntegrateParams p = detail::make_integrate_params(o, cam, poses[1], prep, true);
  int updated = 0;
  for (std::int32_t b = 0; b < static_cast<std::int32_t>(v.num_blocks()); ++b) {
    VoxelBlock a = v.pool().block(b), s = v.pool().block(b);
    const Eigen::Vector3i& c = v.pool().coords(b);
    const int coords[3] = {c.x(), c.y(), c.z()};
    ASSERT_EQ(detail::integrate_block_scalar(p, coords, s), detail::integrate_block_avx2(p, coords, a));
    ASSERT_EQ(s.min_tsdf(), detail::integrate_block_avx2(p, coords, a = v.pool().block(b)));
    for (int i = 0; i < kBlockVoxels; ++i) {
      ASSERT_EQ(a.tsdf[i], s.tsdf[i]);
      ASSERT_EQ(a.weight[i], s.weight[i]);
      ASSERT_EQ(a.r[i], s.r[i]);
      ASSERT_EQ(a.g[i], s.g[i]);
      ASSERT_EQ(a.b[i], s.b[i]);
      updated += a.weight[i] != v.pool().block(b).weight[i];
    }
  }
  EXPECT_GT(updated, 10000);
}

// Memory follows the surface: the same surface in a space of twice the
// extent (twice the depth range, a bigger initial table) or far from the
// origin needs the same blocks; a ball of twice the radius (8x the volume,
// 4x the area) about 4x the blocks.
TEST(Integrate, BlocksFollowTheSurfaceNotTheVolume) {
  const PinholeCamera cam = testing::test_camera();
  const Eigen::Vector3d c(0.0132, -0.0217, 0.25);
  auto blocks = [&](const Eigen::Vector3d& center, double radius, double depth_max, std::size_t initial) {
    TsdfOptions o;
    o.depth_max_m = depth_max;
    o.initial_blocks = initial;
    TsdfVolume v(o);
    testing::fuse(v, testing::ball(center, radius), cam, testing::all_around(center, 4.0 * radius, 12));
    return v.num_blocks();
  };
  const std::size_t base = blocks(c, 0.2, 3.0, 4096);
  EXPECT_EQ(blocks(c, 0.2, 6.0, 8 * 4096), base);
  const Eigen::Vector3d far_away = c + Eigen::Vector3d(1000, -2000, 500) * (kVoxel * kBlockSide);
  EXPECT_EQ(blocks(far_away, 0.2, 3.0, 4096), base);
  const double ratio = static_cast<double>(blocks(c, 0.4, 3.0, 4096)) / static_cast<double>(base);
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
  // And the count is a small multiple of area / block face.
  const double area_blocks = 4 * M_PI * 0.2 * 0.2 / std::pow(kVoxel * kBlockSide, 2);
  EXPECT_LT(static_cast<double>(base), 5.0 * area_blocks);
}

TEST(Integrate, RejectsBadInputWithClearErrors) {
  TsdfVolume v;
  const PinholeCamera cam = testing::test_camera();
  RgbdFrame f = testing::ball_on_floor().render(cam, testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 1)[0]);
  EXPECT_THROW(v.integrate(f, testing::test_camera(1.0), Pose::Identity()), InvalidArgument);
  Pose bad = Pose::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(v.integrate(f, cam, bad), InvalidArgument);
  Pose far = Pose::Identity();
  far.translation().x() = 1e7;
  EXPECT_THROW(v.integrate(f, cam, far), InvalidArgument);
  RgbdFrame wrong_color = f;
  wrong_color.color.resize(10, 10);
  EXPECT_THROW(v.integrate(wrong_color, cam, Pose::Identity()), InvalidArgument);
  TsdfOptions o;
  o.sdf_trunc_m = 0.001;
  EXPECT_THROW(TsdfVolume{o}, InvalidArgument);
  o = TsdfOptions{};
  o.depth_max_m = 0.05;
  EXPECT_THROW(TsdfVolume{o}, InvalidArgument);
  o = TsdfOptions{};
  o.voxel_size_m = -1;
  EXPECT_THROW(TsdfVolume{o}, InvalidArgument);
  o = TsdfOptions{};
  o.allocation_stride_px = 0;
  EXPECT_THROW(TsdfVolume{o}, InvalidArgument);
}

TEST(Integrate, CapacityErrorLeavesTheVolumeUnchanged) {
  const PinholeCamera cam = testing::test_camera();
  const auto poses = testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 4);
  const AnalyticScene scene = testing::ball_on_floor();
  TsdfOptions o;
  o.max_blocks = 300;
  TsdfVolume v(o);
  EXPECT_THROW(v.integrate(scene.render(cam, poses[0]), cam, poses[0]), CapacityError);
  EXPECT_EQ(v.num_blocks(), 0u);
  EXPECT_FALSE(v.voxel(Eigen::Vector3i(0, 0, 0)).has_value());
}

TEST(Integrate, DepthOutsideTheRangeIsIgnored) {
  const PinholeCamera cam = testing::test_camera();
  const Pose pose = testing::orbit(Eigen::Vector3d(0, 0, 0.2), 0.8, 0.5, 1)[0];
  TsdfOptions o;
  o.depth_max_m = 0.5;  // the ball is ~0.75 m away
  TsdfVolume v(o);
  const IntegrateStats s = v.integrate(testing::ball_on_floor().render(cam, pose), cam, pose);
  EXPECT_EQ(s.blocks_touched, 0u);
  EXPECT_EQ(v.num_blocks(), 0u);
}

}  // namespace
}  // namespace objscan::tsdf
