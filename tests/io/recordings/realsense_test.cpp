// RealSense .bag (ROS bag 2.0): the three chunk compressions, the streams'
// intrinsics, depth units and extrinsics from the bag's own topics, and bad
// input (truncated, another bag version, no colour stream).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include "recordings_testing.h"

namespace objscan::io::recordings {
namespace {

using ::testing::HasSubstr;

class RealSenseBag : public ::testing::TestWithParam<const char*> {};

TEST_P(RealSenseBag, ReadsDepthColourIntrinsicsAndUnits) {
  const auto path = recording(GetParam());
  const auto src = open_frame_source(path);
  EXPECT_EQ(src->format_name(), "realsense-bag");
  expect_fixture_camera(*src);  // depth units 0.001 m, from the option or the image
  EXPECT_THAT(src->camera_origin(), HasSubstr("/device_0/sensor_0/Depth_0/info/camera_info"));
  EXPECT_TRUE(src->has_timestamps());
  EXPECT_FALSE(src->has_ground_truth());
  // Same intrinsics, but the colour camera sits 15 mm along x (its tf/0).
  EXPECT_FALSE(src->color_registered());
  ASSERT_TRUE(src->color_camera().has_value());
  EXPECT_DOUBLE_EQ(src->color_camera()->fx, 20.0);
  EXPECT_NEAR(src->color_camera()->depth_to_color_m.x(), 0.015, 1e-9);
  EXPECT_NEAR(src->color_camera()->depth_to_color_m.norm(), 0.015, 1e-9);
  ASSERT_EQ(src->frame_count(), 3u);
  const Read r = read_all(*src);
  ASSERT_EQ(r.frames.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    expect_frame(r, k, 1.0, 1 / 30.0, 16, 12);  // times: the depth messages' record times
    const RgbdFrame& f = r.frames[k];
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) ASSERT_EQ(f.color(x, y), raw_color(x, y, k)) << GetParam() << " " << x << "," << y;
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, RealSenseBag,
                         ::testing::Values("realsense_none.bag", "realsense_bz2.bag", "realsense_lz4.bag"));

TEST(RealSenseBagSelection, StrideAndRangeSkipFrames) {
  SourceOptions o;
  o.frames.stride = 2;
  const auto src = open_frame_source(recording("realsense_lz4.bag"), o);
  ASSERT_EQ(src->frame_count(), 2u);
  const Read r = read_all(*src);
  EXPECT_EQ(r.frames[0].index, 0);
  EXPECT_EQ(r.frames[1].index, 2);
  expect_depth(r.frames[1], 2, 16, 12);
  o.frames = {};
  o.frames.first = 1;
  o.frames.last = 1;
  const Read one = read_all(*open_frame_source(recording("realsense_bz2.bag"), o));
  ASSERT_EQ(one.frames.size(), 1u);
  expect_depth(one.frames[0], 1, 16, 12);
}

TEST(RealSenseBagErrors, MissingColourStream) {
  const auto p = recording("realsense_depth_only.bag");
  const std::string msg = error_of<FormatError>([&] { open_frame_source(p); });
  EXPECT_THAT(msg, HasSubstr(p.string() + ": no colour stream"));
}

TEST(RealSenseBagErrors, AnotherBagVersion) {
  const auto p = edited_copy("realsense_none.bag", [](std::string& b) { b.replace(9, 3, "1.2"); });
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p); }),
              HasSubstr(p.string() + ": ROS bag version 1.2: objscan reads version 2.0"));
}

TEST(RealSenseBagErrors, TruncatedAnywhereIsOneClearError) {
  // Cut in the bag header, inside a chunk, and just before the index: each
  // names the file and says it is truncated or lacks its index.
  for (const double at : {0.1, 0.5, 0.8, 0.97}) {
    const auto p =
        edited_copy("realsense_lz4.bag", [&](std::string& b) { b.resize(static_cast<std::size_t>(b.size() * at)); });
    const std::string msg = error_of<FormatError>([&] { open_frame_source(p); });
    EXPECT_THAT(msg, HasSubstr(p.string() + ": ")) << at;
    EXPECT_TRUE(msg.find("truncated") != std::string::npos || msg.find("no index") != std::string::npos) << msg;
  }
}

TEST(RealSenseBagErrors, AChunkThatClaimsFourGigabytesCostsOnlyWhatItHolds) {
  // Found by fuzz_bag: a chunk header says it decompresses to ~4 GB; the
  // reader used to allocate all of it before decompressing (out of memory).
  const auto p = edited_copy("realsense_lz4.bag", [](std::string& b) {
    const std::size_t size = b.find("size=", b.find("compression=lz4")) + 5;
    b.replace(size, 4, std::string("\x00\x00\x00\xf0", 4));
  });
  rusage before{};
  getrusage(RUSAGE_SELF, &before);
  const std::string msg = error_of<FormatError>([&] { read_all(*open_frame_source(p)); });
  EXPECT_THAT(msg, HasSubstr(p.string() + ": "));
  EXPECT_THAT(msg, HasSubstr("lz4 data decompresses to 2529 bytes, expected 4026531840"));
  rusage after{};
  getrusage(RUSAGE_SELF, &after);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 64 * 1024) << "KiB of peak memory added";
}

TEST(RealSenseBagErrors, CorruptChunkIsABadFrame) {
  // Flip bytes inside the last (bz2) chunk: the frame in it cannot be read,
  // the others can.
  const auto p = edited_copy("realsense_bz2.bag", [](std::string& b) {
    const std::size_t last_chunk = b.rfind("compression=bz2");
    for (std::size_t i = last_chunk + 60; i < last_chunk + 90; ++i) b[i] = static_cast<char>(b[i] ^ 0x5a);
  });
  const auto src = open_frame_source(p);
  const Read r = read_all(*src);
  ASSERT_EQ(r.frames.size(), 3u);
  EXPECT_EQ(r.status[0], FrameStatus::kOk);
  EXPECT_EQ(r.status[2], FrameStatus::kBadFrame);
  EXPECT_THAT(r.messages[2], HasSubstr(p.string() + ":"));
  EXPECT_THAT(r.messages[2], HasSubstr("bzip2"));
}

}  // namespace
}  // namespace objscan::io::recordings
