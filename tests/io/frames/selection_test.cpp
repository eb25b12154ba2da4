// SourceOptions::frames (--stride, --first, --last): the subset every reader
// gives, by the scan's own frame numbers, without decoding skipped frames.
#include <fstream>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "frames_testing.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/redwood_format.h"

namespace objscan::io {
namespace {

namespace fs = std::filesystem;
using namespace testing_frames;
using ::testing::ElementsAre;
using ::testing::DoubleNear;
using ::testing::Pointwise;
using ::testing::HasSubstr;

// What next() gave: the frame numbers (all frames must read).
struct Visit {
  std::vector<std::int64_t> indices;
  std::vector<double> stamps;
  std::vector<double> gt_x;  // world_from_camera_gt's translation x (the frame number, see below)
};

Visit visit(FrameSource& src) {
  Visit v;
  RgbdFrame f;
  for (FrameStatus st; (st = src.next(f)) != FrameStatus::kEnd;) {
    EXPECT_EQ(st, FrameStatus::kOk) << src.message();
    v.indices.push_back(f.index);
    v.stamps.push_back(f.timestamp_s);
    v.gt_x.push_back(f.world_from_camera_gt ? f.world_from_camera_gt->translation().x() : -1.0);
  }
  return v;
}

SourceOptions select(std::int64_t stride, std::optional<std::int64_t> first = std::nullopt,
                     std::optional<std::int64_t> last = std::nullopt) {
  SourceOptions o;
  o.frames.stride = stride;
  o.frames.first = first;
  o.frames.last = last;
  return o;
}

void write_pose(const fs::path& path, double x) {
  std::ofstream(path) << "1 0 0 " << x << "\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
}

// A 7-Scenes folder of frames 500..511 without 505 (a gap in the scan's own
// numbering), each pose's x = its frame number; frame 502's depth is not a PNG.
fs::path seven_scenes_from_500(const std::string& name) {
  const fs::path dir = objscan::testing::make_temp_dir(name);
  fs::copy_file(io_fixture("sevenscenes_tiny") / "camera-intrinsics.txt", dir / "camera-intrinsics.txt");
  for (int n = 500; n <= 511; ++n) {
    if (n == 505) continue;
    const std::string base = fmt::format("frame-{:06d}", n);
    write_png_rgb(dir / (base + ".color.png"), textured_color(kFixtureWidth, kFixtureHeight, n));
    write_png_u16(dir / (base + ".depth.png"), synthetic_depth_mm(kFixtureWidth, kFixtureHeight, n));
    write_pose(dir / (base + ".pose.txt"), n);
  }
  std::ofstream(dir / "frame-000502.depth.png") << "not a png";
  return dir;
}

TEST(FrameSelection, StrideCountsPositionsFromTheFirstFrameInRange) {
  const fs::path dir = seven_scenes_from_500("select_7s");
  // Frames in [503, 510]: 503 504 506 507 508 509 510; every 2nd by position.
  const auto src = open_frame_source(dir, select(2, 503, 510));
  EXPECT_EQ(src->frame_count(), 4u);
  EXPECT_EQ(src->selection().stride, 2);
  EXPECT_EQ(src->selection().first, 503);
  const Visit v = visit(*src);
  EXPECT_THAT(v.indices, ElementsAre(503, 506, 508, 510));
  // Each frame keeps its own ground truth (pose x = frame number).
  EXPECT_THAT(v.gt_x, ElementsAre(503.0, 506.0, 508.0, 510.0));
}

TEST(FrameSelection, SkippedFramesAreNotDecoded) {
  const fs::path dir = seven_scenes_from_500("select_skip");
  // Reading everything meets frame 502's broken depth image ...
  {
    const auto src = open_frame_source(dir);
    RgbdFrame f;
    int bad = 0;
    for (FrameStatus st; (st = src->next(f)) != FrameStatus::kEnd;) bad += st == FrameStatus::kBadFrame;
    EXPECT_EQ(bad, 1);
  }
  // ... a stride that steps over it never opens it: 500 503 507 510.
  const auto src = open_frame_source(dir, select(3));
  EXPECT_THAT(visit(*src).indices, ElementsAre(500, 503, 507, 510));
}

TEST(FrameSelection, ResetStartsAgainAtTheFirstSelectedFrame) {
  const fs::path dir = seven_scenes_from_500("select_reset");
  const auto src = open_frame_source(dir, select(4, 506));
  const Visit a = visit(*src);
  src->reset();
  const Visit b = visit(*src);
  EXPECT_THAT(a.indices, ElementsAre(506, 510));
  EXPECT_EQ(a.indices, b.indices);
}

TEST(FrameSelection, BoundsAloneAndLastOnly) {
  const fs::path dir = seven_scenes_from_500("select_bounds");
  EXPECT_THAT(visit(*open_frame_source(dir, select(1, 509))).indices, ElementsAre(509, 510, 511));
  EXPECT_THAT(visit(*open_frame_source(dir, select(1, std::nullopt, 501))).indices, ElementsAre(500, 501));
  // Bounds need not be frame numbers that exist: [505, 505] has none, [504, 506] two.
  EXPECT_THAT(visit(*open_frame_source(dir, select(1, 504, 506))).indices, ElementsAre(504, 506));
}

TEST(FrameSelection, BadSelectionsNameTheScan) {
  const fs::path dir = seven_scenes_from_500("select_bad");
  const std::string stride = error_of<InvalidArgument>([&] { open_frame_source(dir, select(0)); });
  EXPECT_THAT(stride, HasSubstr(dir.string()));
  EXPECT_THAT(stride, HasSubstr("stride 0"));
  const std::string order = error_of<InvalidArgument>([&] { open_frame_source(dir, select(1, 510, 503)); });
  EXPECT_THAT(order, HasSubstr(dir.string()));
  EXPECT_THAT(order, HasSubstr("after the last"));
  const std::string none = error_of<FormatError>([&] { open_frame_source(dir, select(1, 505, 505)); });
  EXPECT_THAT(none, HasSubstr(dir.string()));
  EXPECT_THAT(none, HasSubstr("no frame selected (frames 505..505)"));
  EXPECT_THAT(none, HasSubstr("numbered 500..511"));
  EXPECT_THAT(error_of<FormatError>([&] { open_frame_source(dir, select(2, 600)); }), HasSubstr("frames 600..last"));
  EXPECT_THROW(select(-1).check(), InvalidArgument);
}

TEST(FrameSelection, EveryReaderKeepsItsFrameNumbersAndTimestamps) {
  SourceOptions tiny = select(2);
  tiny.camera = PinholeCamera{14, 14, 7.5, 5.5, 640, 480};
  // TUM: frames are numbered by position (0, 1, 2); stamps are the colour images'.
  const Visit tum = visit(*open_frame_source(io_fixture("tum_tiny"), tiny));
  EXPECT_THAT(tum.indices, ElementsAre(0, 2));
  EXPECT_NEAR(tum.stamps[1], 1305031102.0 + 0.1 + 2 / 30.0, 1e-6);
  // 7-Scenes (0, 1, 3) and Open3D (0, 1, 2): stride by position, not by number.
  EXPECT_THAT(visit(*open_frame_source(io_fixture("sevenscenes_tiny"), select(2))).indices, ElementsAre(0, 3));
  EXPECT_THAT(visit(*open_frame_source(io_fixture("open3d_tiny"), select(1, 1))).indices, ElementsAre(1, 2));
  // Redwood zip: frames 1..3 with their capture times; frame 3 has no depth (a bad frame, still visited).
  const auto zip = open_frame_source(io_fixture("redwood_tiny.zip"), select(1, 2, 2));
  EXPECT_EQ(zip->frame_count(), 1u);
  RgbdFrame f;
  ASSERT_EQ(zip->next(f), FrameStatus::kOk) << zip->message();
  EXPECT_EQ(f.index, 2);
  EXPECT_NEAR(f.timestamp_s, 0.033366, 1e-9);
  EXPECT_EQ(zip->next(f), FrameStatus::kEnd);
}

TEST(FrameSelection, RedwoodFolderWithStride) {
  const fs::path dir = objscan::testing::make_temp_dir("select_redwood");
  const fs::path folder = dir / "scan";
  fs::create_directories(folder / "rgb");
  fs::create_directories(folder / "depth");
  for (int k = 1; k <= 7; ++k) {
    const std::string base = redwood_name(k, 33366 * (k - 1), "");
    write_jpeg(folder / "rgb" / (base + ".jpg"), textured_color(640, 480, k));
    write_png_u16(folder / "depth" / (base + ".png"), ImageU16(640, 480, static_cast<std::uint16_t>(1000 + k)));
  }
  const Visit v = visit(*open_frame_source(folder, select(3)));
  EXPECT_THAT(v.indices, ElementsAre(1, 4, 7));
  EXPECT_THAT(v.stamps, Pointwise(DoubleNear(1e-9), std::vector<double>{0.0, 3 * 0.033366, 6 * 0.033366}));
}

TEST(FrameSelection, PosesWithoutImages) {
  // read_images = false: numbers, stamps and ground truth, and no decoding (502 reads "ok").
  const fs::path dir = seven_scenes_from_500("select_noimages");
  SourceOptions o = select(1, 501, 503);
  o.read_images = false;
  const auto src = open_frame_source(dir, o);
  const Visit v = visit(*src);
  EXPECT_THAT(v.indices, ElementsAre(501, 502, 503));
  EXPECT_THAT(v.gt_x, ElementsAre(501.0, 502.0, 503.0));
}

}  // namespace
}  // namespace objscan::io
