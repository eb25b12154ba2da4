// Every layout reader on the committed fixtures (values known by formula)
// and on the real recordings in ../shared/data.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frames_testing.h"
#include "objscan/io/frame_source.h"

namespace objscan::io {
namespace {

using namespace testing_frames;
using objscan::testing::PoseNear;

// Reads every frame; fails the test on a bad frame.
std::vector<RgbdFrame> read_all(FrameSource& src) {
  std::vector<RgbdFrame> frames;
  RgbdFrame f;
  for (FrameStatus st; (st = src.next(f)) != FrameStatus::kEnd;) {
    EXPECT_EQ(st, FrameStatus::kOk) << src.message();
    frames.push_back(f);
  }
  return frames;
}

void expect_fixture_frame(const RgbdFrame& f, int k, double scale, bool invalid_65535 = false) {
  ASSERT_EQ(f.depth_m.width(), kFixtureWidth);
  ASSERT_EQ(f.color.width(), kFixtureWidth);
  ASSERT_EQ(f.intensity.width(), kFixtureWidth);
  for (int y = 0; y < kFixtureHeight; ++y)
    for (int x = 0; x < kFixtureWidth; ++x) {
      const std::uint16_t raw = fixture_depth_raw(x, y, k, invalid_65535);
      const float expected = (raw == 0 || raw == 65535) ? 0.0f : static_cast<float>(raw / scale);
      ASSERT_NEAR(f.depth_m(x, y), expected, 1e-6) << x << "," << y;
      ASSERT_EQ(f.color(x, y), fixture_color(x, y, k));
    }
}

TEST(TumReader, FixtureAssociatesAndInterpolatesGroundTruth) {
  SourceOptions o;
  o.camera = PinholeCamera{14, 14, 7.5, 5.5, 640, 480};
  const auto src = open_frame_source(io_fixture("tum_tiny"), o);
  EXPECT_EQ(src->format_name(), "tum");
  EXPECT_EQ(src->camera().width, 16);  // the size comes from the images
  EXPECT_EQ(src->camera().height, 12);
  EXPECT_EQ(src->camera_origin(), "override");
  EXPECT_DOUBLE_EQ(src->depth_scale_per_m(), 5000.0);
  EXPECT_TRUE(src->has_timestamps());
  // 4 colour images, 3 depth images: the last colour image has no depth within 0.02 s.
  ASSERT_EQ(src->frame_count(), 3u);
  const auto frames = read_all(*src);
  ASSERT_EQ(frames.size(), 3u);
  const double t0 = 1305031102.0;
  for (int k = 0; k < 3; ++k) {
    const RgbdFrame& f = frames[k];
    expect_fixture_frame(f, k, 5000.0);
    EXPECT_EQ(f.index, k);
    EXPECT_NEAR(f.timestamp_s, t0 + 0.1 + k / 30.0, 1e-6);  // the colour image's time
    ASSERT_TRUE(f.world_from_camera_gt.has_value());
    // groundtruth.txt: x = t - t0, rotation 0.1 (t - t0) about z, sampled every 10 ms.
    const double dt = f.timestamp_s - t0;
    Pose expected = Pose::Identity();
    expected.linear() = Eigen::AngleAxisd(0.1 * dt, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    expected.translation() = Eigen::Vector3d(dt, 0, 1.5);
    EXPECT_THAT(*f.world_from_camera_gt, PoseNear(expected, 1e-6, 1e-5));
  }
}

TEST(TumReader, TighterToleranceDropsPairs) {
  SourceOptions o;
  o.camera = PinholeCamera{14, 14, 7.5, 5.5, 640, 480};
  o.tum_max_difference_s = 0.003;  // depth is 4 ms after colour
  EXPECT_THAT([&] { open_frame_source(io_fixture("tum_tiny"), o); },
              ::testing::ThrowsMessage<FormatError>(::testing::HasSubstr("no colour image is within")));
}

TEST(SevenScenesReader, FixtureWithGapInvalidValueAndPoses) {
  const auto src = open_frame_source(io_fixture("sevenscenes_tiny"));
  EXPECT_EQ(src->format_name(), "7scenes");
  EXPECT_DOUBLE_EQ(src->camera().fx, 14.0);
  EXPECT_TRUE(src->color_registered());  // its own intrinsics file: not a raw Kinect v1 sequence
  EXPECT_FALSE(src->has_timestamps());
  EXPECT_TRUE(src->has_ground_truth());
  const auto frames = read_all(*src);
  ASSERT_EQ(frames.size(), 3u);
  const int ks[] = {0, 1, 3};
  for (int i = 0; i < 3; ++i) {
    const RgbdFrame& f = frames[i];
    EXPECT_EQ(f.index, ks[i]);
    expect_fixture_frame(f, ks[i], 1000.0, true);  // raw 65535 reads as no depth
    ASSERT_TRUE(f.world_from_camera_gt);
    // The file's rotation is scaled by 1.0002; it must come back orthonormal.
    const Eigen::Matrix3d R = f.world_from_camera_gt->linear();
    EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    Pose expected = Pose::Identity();
    expected.linear() = Eigen::AngleAxisd(0.2 * ks[i], Eigen::Vector3d::UnitZ()).toRotationMatrix();
    expected.translation() = Eigen::Vector3d(ks[i], 0, 0);
    EXPECT_THAT(*f.world_from_camera_gt, PoseNear(expected, 1e-9, 1e-12));
  }
}

TEST(Open3dReader, FixtureWithIntrinsicsJsonAndTrajectory) {
  const auto src = open_frame_source(io_fixture("open3d_tiny"));
  EXPECT_EQ(src->format_name(), "open3d");
  EXPECT_DOUBLE_EQ(src->camera().fx, 15.0);
  EXPECT_DOUBLE_EQ(src->camera().fy, 16.0);
  EXPECT_THAT(src->camera_origin(), ::testing::EndsWith("camera_intrinsic.json"));
  const auto frames = read_all(*src);
  ASSERT_EQ(frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    expect_fixture_frame(frames[k], k, 1000.0);
    ASSERT_TRUE(frames[k].world_from_camera_gt);
    EXPECT_NEAR(frames[k].world_from_camera_gt->translation().y(), k, 1e-12);
  }
}

TEST(FrameSource, OverridesWinOverTheLayout) {
  SourceOptions o;
  o.camera = PinholeCamera{20, 21, 8, 6, 640, 480};
  o.depth_scale_per_m = 2000.0;
  o.load_ground_truth = false;
  o.compute_intensity = false;
  o.invalid_depth_raw = std::vector<std::uint16_t>{fixture_depth_raw(6, 6, 0)};
  const auto src = open_frame_source(io_fixture("open3d_tiny"), o);
  EXPECT_DOUBLE_EQ(src->camera().fy, 21.0);
  EXPECT_FALSE(src->has_ground_truth());
  RgbdFrame f;
  ASSERT_EQ(src->next(f), FrameStatus::kOk);
  EXPECT_FLOAT_EQ(f.depth_m(5, 5), fixture_depth_raw(5, 5, 0) / 2000.0f);
  EXPECT_FLOAT_EQ(f.depth_m(6, 6), 0.0f);  // declared invalid
  EXPECT_FLOAT_EQ(f.depth_m(0, 0), 0.0f);  // raw 0 stays invalid
  EXPECT_FALSE(f.world_from_camera_gt);
  EXPECT_TRUE(f.intensity.empty());

  SourceOptions from_file;
  from_file.intrinsics_file = io_fixture("sevenscenes_tiny/camera-intrinsics.txt");
  EXPECT_DOUBLE_EQ(open_frame_source(io_fixture("open3d_tiny"), from_file)->camera().fx, 14.0);
}

TEST(FrameSource, ResetStartsAgainAndBuffersAreReused) {
  const auto src = open_frame_source(io_fixture("sevenscenes_tiny"));
  RgbdFrame f;
  ASSERT_EQ(src->next(f), FrameStatus::kOk);
  const float* depth = f.depth_m.data();
  const Rgb8* color = f.color.data();
  while (src->next(f) == FrameStatus::kOk) {
    EXPECT_EQ(f.depth_m.data(), depth);
    EXPECT_EQ(f.color.data(), color);
  }
  EXPECT_EQ(src->next(f), FrameStatus::kEnd);
  src->reset();
  ASSERT_EQ(src->next(f), FrameStatus::kOk);
  EXPECT_EQ(f.index, 0);
}

TEST(FrameSource, ForcedFormat) {
  SourceOptions o;
  o.format = SourceFormat::kOpen3d;
  EXPECT_THAT([&] { open_frame_source(io_fixture("sevenscenes_tiny"), o); },
              ::testing::ThrowsMessage<FormatError>(::testing::HasSubstr("expected an Open3D RGB-D folder")));
  EXPECT_EQ(parse_source_format("7scenes"), SourceFormat::kSevenScenes);
  EXPECT_THROW(parse_source_format("kinect"), InvalidArgument);
}

TEST(FrameSource, OptionsAreChecked) {
  SourceOptions o;
  o.camera = PinholeCamera::primesense();
  o.intrinsics_file = "x.json";
  EXPECT_THROW(o.check(), InvalidArgument);
  SourceOptions s;
  s.depth_scale_per_m = -1;
  EXPECT_THROW(s.check(), InvalidArgument);
  EXPECT_THROW(open_frame_source(io_fixture("open3d_tiny"), s), InvalidArgument);
  SourceOptions t;
  t.tum_max_difference_s = 0;
  EXPECT_THROW(t.check(), InvalidArgument);
}

// ---- real recordings ----

TEST(RealData, SevenScenesRedkitchen) {
  OBJSCAN_REQUIRE_SHARED(dir, "7scenes-redkitchen");
  const auto src = open_frame_source(dir);
  EXPECT_EQ(src->format_name(), "7scenes");
  EXPECT_EQ(src->frame_count(), 500u);
  EXPECT_EQ(src->camera(), (PinholeCamera{585, 585, 320, 240, 640, 480}));
  EXPECT_FALSE(src->color_registered());  // raw Kinect v1: colour from the second camera
  RgbdFrame f;
  ASSERT_EQ(src->next(f), FrameStatus::kOk) << src->message();
  EXPECT_EQ(f.index, 0);
  EXPECT_EQ(f.color.width(), 640);
  EXPECT_EQ(f.color.height(), 480);
  ASSERT_TRUE(f.world_from_camera_gt);
  // frame-000000.pose.txt: translation (-0.3405, 0.0165, 0.2966).
  EXPECT_NEAR(f.world_from_camera_gt->translation().x(), -0.34045634, 1e-8);
  EXPECT_NEAR(f.world_from_camera_gt->translation().z(), 0.29656917, 1e-8);
  const double valid = valid_depth_fraction(f.depth_m);
  EXPECT_GT(valid, 0.6);
  float lo = 1e9f, hi = 0;
  for (std::size_t i = 0; i < f.depth_m.size(); ++i)
    if (f.depth_m.data()[i] > 0) lo = std::min(lo, f.depth_m.data()[i]), hi = std::max(hi, f.depth_m.data()[i]);
  EXPECT_GT(lo, 0.4f);   // Kinect v1 range; 65535 must not appear as 65.5 m
  EXPECT_LT(hi, 5.0f);
}

TEST(RealData, ThreeDMatchFrames) {
  OBJSCAN_REQUIRE_SHARED(dir, "3dmatch-frames/nvblox/tests/data/3dmatch");
  const auto src = open_frame_source(dir);  // the scene folder: opens its one sequence
  EXPECT_EQ(src->format_name(), "7scenes");
  EXPECT_NEAR(src->camera().fx, 570.342205, 1e-9);
  EXPECT_TRUE(src->color_registered());  // not Kinect v1 intrinsics
  const auto frames = read_all(*src);
  ASSERT_EQ(frames.size(), 5u);
  const std::int64_t expected[] = {0, 1, 2, 116, 422};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(frames[i].index, expected[i]);
    EXPECT_TRUE(frames[i].world_from_camera_gt);
    EXPECT_GT(valid_depth_fraction(frames[i].depth_m), 0.5);
  }
  EXPECT_NEAR(frames[0].world_from_camera_gt->translation().x(), 1.973046, 1e-9);
  // Opening the sequence folder directly finds the intrinsics one level up.
  EXPECT_NEAR(open_frame_source(dir / "seq-01")->camera().fx, 570.342205, 1e-9);
}

TEST(RealData, Open3dRgbd) {
  OBJSCAN_REQUIRE_SHARED(dir, "open3d-testdata/RGBD");
  SourceOptions o;
  o.intrinsics_file = dir.parent_path() / "camera_primesense.json";
  const auto src = open_frame_source(dir, o);
  EXPECT_EQ(src->format_name(), "open3d");
  EXPECT_TRUE(src->has_ground_truth());
  const auto frames = read_all(*src);
  ASSERT_EQ(frames.size(), 5u);
  ASSERT_TRUE(frames[1].world_from_camera_gt);
  // trajectory.log, pose 1: translation (-0.31036, 0.59631, 2.12604).
  EXPECT_NEAR(frames[1].world_from_camera_gt->translation().y(), 0.5963093994288613, 1e-12);
  for (const RgbdFrame& f : frames) {
    EXPECT_EQ(f.depth_m.width(), 640);
    EXPECT_GT(valid_depth_fraction(f.depth_m), 0.5);
  }
}

TEST(RealData, IclNuimLivingRoom) {
  OBJSCAN_REQUIRE_SHARED(dir, "icl-nuim-livingroom1-clean");
  const auto src = open_frame_source(dir);
  EXPECT_EQ(src->format_name(), "open3d");
  EXPECT_EQ(src->frame_count(), 211u);
  // test_scene/trajectory.log is Open3D's output, not ground truth: not picked up.
  EXPECT_FALSE(src->has_ground_truth());
  RgbdFrame f;
  ASSERT_EQ(src->next(f), FrameStatus::kOk) << src->message();
  EXPECT_EQ(f.index, 0);
  EXPECT_GT(valid_depth_fraction(f.depth_m), 0.9);  // clean synthetic depth
  float hi = 0;
  for (std::size_t i = 0; i < f.depth_m.size(); ++i) hi = std::max(hi, f.depth_m.data()[i]);
  EXPECT_LT(hi, 6.0f);
  EXPECT_GT(hi, 1.0f);
}

}  // namespace
}  // namespace objscan::io
