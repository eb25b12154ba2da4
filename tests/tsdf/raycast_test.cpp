// Raycasts of a fused analytic scene against its exact renderings.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "objscan/core/parallel.h"
#include "objscan/tsdf/preview.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {
namespace {

using testing::AnalyticScene;

const double kVoxel = TsdfOptions{}.voxel_size_m;

class RaycastBall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const testing::FusedBall& ball = testing::fused_ball();  // shared with mesh_test.cpp
    scene_ = &ball.scene;
    poses_ = &ball.poses;
    volume_ = &ball.volume;
  }

  struct Agreement {
    double depth_within_voxel = 0;  // of the pixels with rendered depth
    double normal_within_10deg = 0;
    double mean_color_error = 0;
    int valid = 0;
  };
  static Agreement compare(const PinholeCamera& cam, const Pose& pose) {
    RaycastMaps maps;
    volume_->raycast(cam, pose, maps);
    const RgbdFrame truth = scene_->render(cam, pose, TsdfOptions{}.depth_max_m);  // the fused range
    Agreement a;
    int depth_ok = 0, normal_ok = 0, hits = 0;
    double color_err = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const float d = truth.depth_m(x, y);
        if (d <= 0) continue;
        ++a.valid;
        const float r = maps.depth_m(x, y);
        if (r <= 0 || std::abs(r - d) > kVoxel) continue;
        ++depth_ok;
        const Eigen::Vector3d p_w = pose * cam.unproject<double>(x, y, d);
        const Eigen::Vector3f n_true = (pose.linear().transpose() * scene_->normal(p_w)).cast<float>();
        normal_ok += maps.normal_in_camera(x, y).dot(n_true) > std::cos(10.0 * M_PI / 180.0);
        const Rgb8 c = maps.color(x, y), t = truth.color(x, y);
        color_err += (std::abs(c.r - t.r) + std::abs(c.g - t.g) + std::abs(c.b - t.b)) / 3.0;
        ++hits;
        EXPECT_NEAR(maps.vertex_in_camera(x, y).z(), r, 1e-6);
      }
    a.depth_within_voxel = static_cast<double>(depth_ok) / a.valid;
    a.normal_within_10deg = static_cast<double>(normal_ok) / std::max(hits, 1);
    a.mean_color_error = color_err / std::max(hits, 1);
    return a;
  }

  static const AnalyticScene* scene_;
  static const std::vector<Pose>* poses_;
  static const TsdfVolume* volume_;
};
const AnalyticScene* RaycastBall::scene_ = nullptr;
const std::vector<Pose>* RaycastBall::poses_ = nullptr;
const TsdfVolume* RaycastBall::volume_ = nullptr;

TEST_F(RaycastBall, DepthAtAnIntegratedPoseMatchesTheFrameWithinAVoxel) {
  for (int k : {0, 7, 13}) {
    const Agreement a = compare(testing::test_camera(), (*poses_)[k]);
    std::printf("pose %d: depth within a voxel %.4f, normals within 10 deg %.4f, colour error %.2f levels\n", k,
                a.depth_within_voxel, a.normal_within_10deg, a.mean_color_error);
    EXPECT_GT(a.valid, 30000);
    EXPECT_GE(a.depth_within_voxel, 0.95) << "pose " << k;
    EXPECT_GE(a.normal_within_10deg, 0.9) << "pose " << k;
    EXPECT_LT(a.mean_color_error, 6.0) << "pose " << k;
  }
}

TEST_F(RaycastBall, WorksAtAnyResolution) {
  // 160x120 and 640x480 views of an integrated pose.
  for (double scale : {0.5, 2.0}) {
    const Agreement a = compare(testing::test_camera().scaled(scale), (*poses_)[3]);
    EXPECT_GE(a.depth_within_voxel, 0.95) << "scale " << scale;
  }
}

TEST_F(RaycastBall, ANovelPoseBetweenTheViewsMatchesToo) {
  const Pose between = interpolate((*poses_)[4], (*poses_)[5], 0.5);
  const Agreement a = compare(testing::test_camera(), between);
  EXPECT_GE(a.depth_within_voxel, 0.95);
}

TEST_F(RaycastBall, NothingIsHitLookingAway) {
  RaycastMaps maps;
  const Pose away = testing::look_at(Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(0, 0, 5));
  volume_->raycast(testing::test_camera(), away, maps);
  EXPECT_EQ(hit_fraction(maps), 0.0);
}

TEST_F(RaycastBall, IsDeterministicAcrossThreadCounts) {
  RaycastMaps a, b;
  const PinholeCamera cam = testing::test_camera();
  volume_->raycast(cam, (*poses_)[2], a);
  {
    ThreadLimit one(1);
    volume_->raycast(cam, (*poses_)[2], b);
  }
  EXPECT_TRUE(a.depth_m == b.depth_m);
  EXPECT_TRUE(a.normal_in_camera == b.normal_in_camera);
  EXPECT_TRUE(a.color == b.color);
}

TEST_F(RaycastBall, WithoutColourTheGeometryIsTheSame) {
  // The tracker's path (depth, vertex, normal only) gives the same maps.
  RaycastMaps full, lean;
  const PinholeCamera cam = testing::test_camera();
  volume_->raycast(cam, (*poses_)[5], full);
  RaycastOptions o;
  o.compute_colors = false;
  volume_->raycast(cam, (*poses_)[5], lean, o);
  EXPECT_GT(hit_fraction(lean), 0.3);
  EXPECT_TRUE(full.depth_m == lean.depth_m);
  EXPECT_TRUE(full.vertex_in_camera == lean.vertex_in_camera);
  EXPECT_TRUE(full.normal_in_camera == lean.normal_in_camera);
  EXPECT_TRUE(lean.color.empty());
}

TEST_F(RaycastBall, PreviewShowsColourAndLitSurfaceWhereTheRayHits) {
  RaycastMaps maps;
  const PinholeCamera cam = testing::test_camera();
  volume_->raycast(cam, (*poses_)[1], maps);
  const ImageRgb8 img = preview_image(maps);
  ASSERT_EQ(img.width(), 2 * cam.width);
  ASSERT_EQ(img.height(), cam.height);
  int hits = 0, bright = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const bool hit = maps.depth_m(x, y) > 0.0f;
      const Rgb8 shade = img(cam.width + x, y);
      EXPECT_EQ(shade == kPreviewBackground, !hit) << x << "," << y;
      if (!hit) continue;
      EXPECT_EQ(img(x, y), maps.color(x, y));
      EXPECT_TRUE(shade.r == shade.g && shade.g == shade.b);
      ++hits;
      bright += shade.r >= 128;  // facing the camera within ~60 degrees
    }
  EXPECT_GT(bright, hits / 2);  // an orbit looks at the ball and the floor mostly head-on
  RaycastOptions no_colour;
  no_colour.compute_colors = false;
  RaycastMaps lean;
  volume_->raycast(cam, (*poses_)[1], lean, no_colour);
  EXPECT_THROW(preview_image(lean), InvalidArgument);
}

// raycast_near with the depth the frame at that pose saw (the tracker's
// model) against the full raycast: the same surface, found near the band.
struct NearVsFull {
  double hit_agreement = 0;  // pixels where both hit or both miss
  double depth_within = 0;   // of the pixels both hit: depths within 0.1 voxel
  double normal_within = 0;  // ... and normals within 2 degrees
};
NearVsFull near_vs_full(const TsdfVolume& v, const PinholeCamera& cam, const Pose& pose, const ImageF& depth,
                        const PinholeCamera& depth_cam) {
  RaycastMaps full, near;
  RaycastOptions o;
  o.compute_colors = false;
  v.raycast(cam, pose, full, o);
  v.raycast_near(cam, pose, depth, depth_cam, near, o);
  int agree = 0, both = 0, depth_ok = 0, normal_ok = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const float a = full.depth_m(x, y), b = near.depth_m(x, y);
      agree += (a > 0) == (b > 0);
      if (a <= 0 || b <= 0) continue;
      ++both;
      if (std::abs(a - b) > 0.1 * kVoxel) continue;
      ++depth_ok;
      normal_ok += full.normal_in_camera(x, y).dot(near.normal_in_camera(x, y)) > std::cos(2.0 * M_PI / 180.0);
      EXPECT_NEAR(near.vertex_in_camera(x, y).z(), b, 1e-6);
    }
  const double n = static_cast<double>(cam.width) * cam.height;
  return {agree / n, static_cast<double>(depth_ok) / std::max(both, 1), static_cast<double>(normal_ok) / std::max(both, 1)};
}

TEST_F(RaycastBall, NearTheFramesDepthFindsTheSameSurfaceAsTheFullRaycast) {
  const PinholeCamera frame_cam = testing::test_camera();
  for (int k : {0, 7, 13}) {
    const ImageF depth = scene_->render(frame_cam, (*poses_)[k], TsdfOptions{}.depth_max_m).depth_m;
    // The tracker's case (a coarser model than the frame) and the frame's own resolution.
    for (double scale : {0.25, 1.0}) {
      const NearVsFull r = near_vs_full(*volume_, frame_cam.scaled(scale), (*poses_)[k], depth, frame_cam);
      std::printf("pose %d, scale %.2f: hit agreement %.4f, depth within 0.1 voxel %.4f, normal within 2 deg %.4f\n", k,
                  scale, r.hit_agreement, r.depth_within, r.normal_within);
      EXPECT_GE(r.hit_agreement, 0.995) << "pose " << k << " scale " << scale;
      EXPECT_GE(r.depth_within, 0.99) << "pose " << k << " scale " << scale;
      EXPECT_GE(r.normal_within, 0.99) << "pose " << k << " scale " << scale;
    }
  }
}

TEST_F(RaycastBall, NearADepthWithoutSurfaceFallsBackToTheWholeRay) {
  // Every depth 20 cm in front of the truth: the bands hold no crossing, every
  // ray marches its whole range and finds what raycast finds.
  const PinholeCamera cam = testing::test_camera();
  const Pose& pose = (*poses_)[4];
  ImageF in_front = scene_->render(cam, pose, TsdfOptions{}.depth_max_m).depth_m;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (in_front(x, y) > 0.5f) in_front(x, y) -= 0.2f;
  const NearVsFull r = near_vs_full(*volume_, cam.scaled(0.5), pose, in_front, cam);
  EXPECT_GE(r.hit_agreement, 0.999);
  EXPECT_GE(r.depth_within, 0.99);
}

TEST_F(RaycastBall, NearAHoleInTheDepthTakesTheNeighboursBandAndNothingSeenGivesNothing) {
  const PinholeCamera cam = testing::test_camera();
  const PinholeCamera model = cam.scaled(0.25);  // 4x4 depth pixels per model pixel
  const Pose& pose = (*poses_)[6];
  ImageF holed = scene_->render(cam, pose, TsdfOptions{}.depth_max_m).depth_m;
  // Columns of model pixels 20-21 and rows 15-16 see nothing themselves.
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if ((x >= 80 && x < 88) || (y >= 60 && y < 68)) holed(x, y) = 0.0f;
  const NearVsFull r = near_vs_full(*volume_, model, pose, holed, cam);
  EXPECT_GE(r.hit_agreement, 0.995);
  EXPECT_GE(r.depth_within, 0.99);
  RaycastMaps maps;
  volume_->raycast_near(model, pose, ImageF(cam.width, cam.height, 0.0f), cam, maps);
  EXPECT_EQ(hit_fraction(maps), 0.0);
}

TEST_F(RaycastBall, NearIsDeterministicAcrossThreadCounts) {
  const PinholeCamera cam = testing::test_camera();
  const ImageF depth = scene_->render(cam, (*poses_)[2], TsdfOptions{}.depth_max_m).depth_m;
  RaycastMaps a, b;
  volume_->raycast_near(cam.scaled(0.25), (*poses_)[2], depth, cam, a);
  {
    ThreadLimit one(1);
    volume_->raycast_near(cam.scaled(0.25), (*poses_)[2], depth, cam, b);
  }
  EXPECT_GT(hit_fraction(a), 0.3);
  EXPECT_TRUE(a.depth_m == b.depth_m);
  EXPECT_TRUE(a.normal_in_camera == b.normal_in_camera);
  EXPECT_TRUE(a.color == b.color);
}

TEST(Raycast, NearRejectsADepthImageOfAnotherSize) {
  TsdfVolume v;
  RaycastMaps maps;
  const PinholeCamera cam = testing::test_camera();
  EXPECT_THROW(v.raycast_near(cam, Pose::Identity(), ImageF(cam.width / 2, cam.height), cam, maps), InvalidArgument);
}

TEST(Raycast, RejectsBadOptions) {
  TsdfVolume v;
  RaycastMaps maps;
  RaycastOptions o;
  o.depth_max_m = 0.05;
  EXPECT_THROW(v.raycast(testing::test_camera(), Pose::Identity(), maps, o), InvalidArgument);
  PinholeCamera bad = testing::test_camera();
  bad.fx = 0;
  EXPECT_THROW(v.raycast(bad, Pose::Identity(), maps), InvalidArgument);
}

}  // namespace
}  // namespace objscan::tsdf
