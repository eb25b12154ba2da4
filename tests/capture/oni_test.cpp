// .oni recordings: written by an independent writer (oni_test_file.h), read
// back through OpenNI2's own file playback by io (a scan format of info,
// reconstruct and integrate) and capture (the oni: device).
#include <fstream>

#include "capture_testing.h"
#include "objscan/capture/device.h"
#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/oni_stream.h"
#include "oni_test_file.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

#define OBJSCAN_REQUIRE_OPENNI() \
  if (!io::openni_available()) GTEST_SKIP() << "objscan was built without OpenNI2 (libopenni2-dev)"

std::vector<testing::OniTestFrame> test_frames(int n) {
  std::vector<testing::OniTestFrame> out;
  for (int i = 0; i < n; ++i) {
    const CapturedFrame f = testing::synth_frame(i);
    out.push_back({f.depth_mm, f.color, static_cast<std::uint64_t>(1000 + i * 33367)});
  }
  return out;
}

fs::path write_test_oni(const fs::path& dir, int n) {
  const fs::path file = dir / "scan.oni";
  testing::write_oni_test_file(file, PinholeCamera::primesense(), test_frames(n));
  return file;
}

TEST(Oni, OpenNi2PlaysAGeneratedRecordingBackFrameForFrame) {
  OBJSCAN_REQUIRE_OPENNI();
  const fs::path dir = testing::make_temp_dir("oni");
  const fs::path file = write_test_oni(dir, 8);
  const auto frames = test_frames(8);
  auto src = io::open_frame_source(file);
  EXPECT_EQ(src->format_name(), "oni");
  ASSERT_EQ(src->frame_count(), 8u);
  EXPECT_TRUE(src->has_timestamps());
  const PinholeCamera c = src->camera();
  EXPECT_EQ(c.width, 640);
  EXPECT_NEAR(c.fx, 525.0, 1e-3);  // from the recorded field of view (float in OpenNI)
  EXPECT_NEAR(c.fy, 525.0, 1e-3);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  RgbdFrame f;
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(src->next(f), io::FrameStatus::kOk) << src->message();
    EXPECT_EQ(f.index, i + 1);  // OpenNI numbers frames from 1
    EXPECT_EQ(std::llround(f.timestamp_s * 1e6), static_cast<long long>(frames[i].timestamp_us));
    EXPECT_EQ(f.color, frames[i].color);  // uncompressed: exact
    RgbdFrame expected;
    CapturedFrame cf;
    cf.depth_mm = frames[i].depth_mm;
    cf.color = frames[i].color;
    to_rgbd(cf, expected);
    EXPECT_EQ(f.depth_m, expected.depth_m);
  }
  EXPECT_EQ(src->next(f), io::FrameStatus::kEnd);
  src->reset();
  ASSERT_EQ(src->next(f), io::FrameStatus::kOk);
  EXPECT_EQ(f.index, 1);
}

TEST(Oni, AFrameSelectionAppliesAsItReads) {
  OBJSCAN_REQUIRE_OPENNI();
  const fs::path dir = testing::make_temp_dir("oni");
  const fs::path file = write_test_oni(dir, 9);
  io::SourceOptions o;
  o.frames.first = 2;
  o.frames.last = 8;
  o.frames.stride = 3;
  auto src = io::open_frame_source(file, o);
  EXPECT_EQ(src->frame_count(), 3u);
  std::vector<std::int64_t> seen;
  RgbdFrame f;
  while (src->next(f) == io::FrameStatus::kOk) seen.push_back(f.index);
  EXPECT_THAT(seen, ::testing::ElementsAre(2, 5, 8));
}

TEST(Oni, InfoAndReconstructReadIt) {
  OBJSCAN_REQUIRE_OPENNI();
  const fs::path dir = testing::make_temp_dir("oni");
  const fs::path file = write_test_oni(dir, 10);
  const testing::CliRun info = testing::run_objscan("info " + file.string());
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_THAT(info.out, ::testing::HasSubstr("format        oni"));
  EXPECT_THAT(info.out, ::testing::HasSubstr("10 read (10 ok, 0 bad)"));
  const testing::CliRun rec = testing::run_objscan("reconstruct " + file.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(rec.code, 0) << rec.out;
  EXPECT_TRUE(fs::exists(dir / "out" / "mesh.ply"));
  const testing::CliRun integ =
      testing::run_objscan("integrate " + file.string() + " --poses " + (dir / "out" / "trajectory.txt").string() +
                           " -o " + (dir / "integrated.ply").string());
  EXPECT_EQ(integ.code, 0) << integ.out;
}

TEST(Oni, TheOniDeviceDeliversTheRecordingsFrames) {
  OBJSCAN_REQUIRE_OPENNI();
  const fs::path dir = testing::make_temp_dir("oni");
  const fs::path file = write_test_oni(dir, 5);
  DeviceOptions o;
  o.rate = 0.0;  // OpenNI's manual playback: every frame
  auto d = open_device("oni:" + file.string(), o);
  EXPECT_EQ(d->info().kind, "oni");
  CapturedFrame f;
  const auto frames = test_frames(5);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(d->read(f, 3000), ReadStatus::kOk);
    EXPECT_EQ(f.number, i + 1);
    EXPECT_EQ(f.depth_mm, frames[i].depth_mm);
  }
  EXPECT_EQ(d->read(f, 3000), ReadStatus::kEnd);
}

TEST(Oni, AFileOpenNi2CannotPlayIsAnErrorNamingIt) {
  OBJSCAN_REQUIRE_OPENNI();
  const fs::path dir = testing::make_temp_dir("oni");
  const fs::path file = dir / "broken.oni";
  std::ofstream(file, std::ios::binary) << "NI10 this is not a recording";
  try {
    io::open_frame_source(file);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(file.string()));
  }
}

}  // namespace
}  // namespace objscan::capture
