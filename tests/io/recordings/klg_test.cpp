// ElasticFusion .klg: raw and zlib depth, JPEG colour, a frame without
// colour, the size from the JPEG, and bad input.
#include <cstring>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "recordings_testing.h"

namespace objscan::io::recordings {
namespace {

using ::testing::HasSubstr;

SourceOptions with_camera() {
  SourceOptions o;
  o.camera = PinholeCamera{20, 20, 7.5, 7.5, 640, 480};
  return o;
}

TEST(Klg, ReadsRawAndZlibDepthAndJpegColour) {
  const auto src = open_frame_source(recording("elasticfusion.klg"), with_camera());
  EXPECT_EQ(src->format_name(), "klg");
  EXPECT_EQ(src->camera().width, 16);  // from the colour JPEG
  EXPECT_EQ(src->camera().height, 16);
  EXPECT_DOUBLE_EQ(src->depth_scale_per_m(), 1000.0);
  EXPECT_TRUE(src->color_registered());
  EXPECT_TRUE(src->has_timestamps());
  ASSERT_EQ(src->frame_count(), 4u);
  const Read r = read_all(*src);
  ASSERT_EQ(r.frames.size(), 4u);
  for (int k = 0; k < 3; ++k) {  // frame 0's depth is stored raw, 1 and 2 zlib-compressed
    expect_frame(r, k, 1.0, 0.033333, 16, 16);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const std::uint8_t g = grey_level(x / 8, y / 8, k);
        ASSERT_EQ(r.frames[k].color(x, y), (Rgb8{g, g, g})) << k << ": " << x << "," << y;
      }
  }
  // Frame 3 has no image: a bad frame, and reading went on to the end.
  EXPECT_EQ(r.status[3], FrameStatus::kBadFrame);
  EXPECT_THAT(r.messages[3], HasSubstr("frame 3 has depth but no colour"));
}

TEST(Klg, DefaultIntrinsicsAreElasticFusionsFor640x480) {
  // ElasticFusion's 528/320/240 are for 640x480; this log is 16x16.
  const auto p = recording("elasticfusion.klg");
  const std::string msg = error_of<FormatError>([&] { open_frame_source(p); });
  EXPECT_THAT(msg, HasSubstr(p.string() + ": images are 16x16, but the default (ElasticFusion: 528, 528, 320, 240)"));
}

TEST(KlgErrors, Truncated) {
  for (const std::size_t keep : {2u, 30u, 700u, 2000u}) {
    const auto p = edited_copy("elasticfusion.klg", [&](std::string& b) { b.resize(keep); });
    const std::string msg = error_of<FormatError>([&] { open_frame_source(p, with_camera()); });
    EXPECT_THAT(msg, HasSubstr(p.string() + ": truncated")) << keep;
  }
}

TEST(KlgErrors, NegativeFrameCountAndSizes) {
  auto p = edited_copy("elasticfusion.klg", [](std::string& b) { b[3] = static_cast<char>(0x80); });
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p, with_camera()); }), HasSubstr("is negative"));
  p = edited_copy("elasticfusion.klg", [](std::string& b) {
    const std::int32_t bad = -5;
    std::memcpy(&b[4 + 8], &bad, 4);  // frame 0's depth size
  });
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(p, with_camera()); }),
              HasSubstr("frame 0 (byte 4): depth size -5"));
}

TEST(KlgErrors, CorruptZlibDepthIsABadFrame) {
  const auto p = edited_copy("elasticfusion.klg", [](std::string& b) {
    // Frame 1 starts after frame 0 (header, 512 raw depth bytes, its JPEG).
    std::int32_t image0;
    std::memcpy(&image0, &b[4 + 12], 4);
    const std::size_t frame1 = 4 + 16 + 512 + static_cast<std::size_t>(image0);
    for (std::size_t i = frame1 + 16 + 2; i < frame1 + 16 + 12; ++i) b[i] = static_cast<char>(~b[i]);
  });
  const Read r = read_all(*open_frame_source(p, with_camera()));
  EXPECT_EQ(r.status[0], FrameStatus::kOk);
  EXPECT_EQ(r.status[1], FrameStatus::kBadFrame);
  EXPECT_THAT(r.messages[1], HasSubstr(p.string() + ":frame 1 depth: corrupt or truncated zlib data"));
  EXPECT_EQ(r.status[2], FrameStatus::kOk);
}

}  // namespace
}  // namespace objscan::io::recordings
