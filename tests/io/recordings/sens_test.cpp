// ScanNet .sens: header intrinsics and extrinsics, per-frame poses as ground
// truth (one unknown), JPEG colour of another size scaled to the depth's,
// zlib and raw depth, and bad input.
#include <cmath>
#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/core/se3.h"
#include "recordings_testing.h"

namespace objscan::io::recordings {
namespace {

using objscan::testing::PoseNear;
using ::testing::HasSubstr;

// make_recordings.py sens_pose(k): rotation 0.1 k about z, translation (0.1 k, 0, 0.5).
Pose sens_pose(int k) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(0.1 * k, 0.0, 0.5);
  return p;
}

TEST(Sens, JpegColourOfAnotherSizeZlibDepthAndPoses) {
  const auto src = open_frame_source(recording("scannet.sens"));
  EXPECT_EQ(src->format_name(), "sens");
  expect_fixture_camera(*src);
  EXPECT_TRUE(src->has_ground_truth());
  EXPECT_TRUE(src->has_timestamps());
  // Colour: 32x24 with f = 40, scaled to 16x12 (f = 20, cx = (15.5 + 0.5) / 2 - 0.5),
  // 1 cm from the depth camera (the depth extrinsic).
  EXPECT_FALSE(src->color_registered());
  ASSERT_TRUE(src->color_camera().has_value());
  EXPECT_DOUBLE_EQ(src->color_camera()->fx, 20.0);
  EXPECT_DOUBLE_EQ(src->color_camera()->cx, 7.5);
  EXPECT_NEAR(src->color_camera()->depth_to_color_m.x(), 0.01, 1e-7);
  const Read r = read_all(*src);
  ASSERT_EQ(r.frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    expect_frame(r, k, 2.0, 0.033333, 16, 12);
    const RgbdFrame& f = r.frames[k];
    // Depth pixel x samples colour x' = 2x + 0.5, inside colour block x / 4.
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) {
        const std::uint8_t g = grey_level(x / 4, y / 4, k);
        ASSERT_EQ(f.color(x, y), (Rgb8{g, g, g})) << k << ": " << x << "," << y;
      }
    if (k == 1) {
      EXPECT_FALSE(f.world_from_camera_gt.has_value());  // -inf: the pose is unknown
    } else {
      ASSERT_TRUE(f.world_from_camera_gt.has_value());
      EXPECT_THAT(*f.world_from_camera_gt, PoseNear(sens_pose(k), 1e-6, 1e-6));
    }
  }
}

TEST(Sens, RawColourAndDepthOfOneCamera) {
  const auto src = open_frame_source(recording("scannet_raw.sens"));
  EXPECT_TRUE(src->color_registered());  // same intrinsics, size and place
  EXPECT_FALSE(src->color_camera().has_value());
  const Read r = read_all(*src);
  ASSERT_EQ(r.frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(r.status[k], FrameStatus::kOk) << r.messages[k];
    expect_depth(r.frames[k], k, 16, 12);
    EXPECT_EQ(r.frames[k].color(5, 7), raw_color(5, 7, k));
    EXPECT_EQ(r.frames[k].color(15, 11), raw_color(15, 11, k));
  }
}

TEST(Sens, PosesWithoutImages) {
  SourceOptions o;
  o.read_images = false;
  const Read r = read_all(*open_frame_source(recording("scannet.sens"), o));
  ASSERT_EQ(r.frames.size(), 3u);
  ASSERT_TRUE(r.frames[2].world_from_camera_gt.has_value());
  EXPECT_THAT(*r.frames[2].world_from_camera_gt, PoseNear(sens_pose(2), 1e-6, 1e-6));
}

TEST(SensErrors, WrongVersion) {
  const auto p = edited_copy("scannet.sens", [](std::string& b) { b[0] = 3; });
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p); }),
              HasSubstr(p.string() + ": .sens version 3: objscan reads version 4"));
}

TEST(SensErrors, Truncated) {
  for (const std::size_t keep : {6u, 200u, 400u, 1000u, 1800u}) {
    const auto p = edited_copy("scannet.sens", [&](std::string& b) { b.resize(keep); });
    EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p); }), HasSubstr(p.string() + ": truncated")) << keep;
  }
}

TEST(SensErrors, UnsupportedDepthCompression) {
  // The depth compression field follows the name (9 bytes) and four 4x4 matrices.
  const auto p = edited_copy("scannet.sens", [](std::string& b) {
    const std::int32_t occi = 2;
    std::memcpy(&b[12 + 9 + 256 + 4], &occi, 4);
  });
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p); }), HasSubstr("occi_ushort (2) is not supported"));
}

}  // namespace
}  // namespace objscan::io::recordings
