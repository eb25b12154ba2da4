#include "objscan/capture/device.h"

#include <chrono>

#include "capture_testing.h"
#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/oni_stream.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double play_all(Device& d, std::vector<CapturedFrame>* out = nullptr) {
  const auto start = Clock::now();
  CapturedFrame f;
  while (d.read(f, 1000) == ReadStatus::kOk)
    if (out) out->push_back(f);
  return std::chrono::duration<double>(Clock::now() - start).count();
}

TEST(Device, ReplayKeepsTheScansFrameNumbersTimestampsAndDepth) {
  const fs::path dir = testing::make_temp_dir("device");
  const fs::path zip = testing::write_synth_scan(dir, "scan", 6);
  DeviceOptions o;
  o.rate = 0.0;
  auto d = open_device("replay:" + zip.string(), o);
  EXPECT_EQ(d->info().kind, "replay");
  EXPECT_TRUE(d->info().lock_step);
  EXPECT_TRUE(d->info().camera == PinholeCamera::primesense());
  std::vector<CapturedFrame> frames;
  play_all(*d, &frames);
  auto src = io::open_frame_source(zip);
  RgbdFrame r;
  ASSERT_EQ(frames.size(), 6u);
  for (const CapturedFrame& f : frames) {
    ASSERT_EQ(src->next(r), io::FrameStatus::kOk);
    EXPECT_EQ(f.number, r.index);
    EXPECT_EQ(f.timestamp_us, std::llround(r.timestamp_s * 1e6));
    RgbdFrame back;
    to_rgbd(f, back);
    EXPECT_EQ(back.depth_m, r.depth_m) << "frame " << f.number;  // mm -> m -> mm is exact
    EXPECT_EQ(f.color, r.color);
  }
}

TEST(Device, ReplayPlaysAtItsRecordedRateTimesTheRate) {
  const fs::path dir = testing::make_temp_dir("device");
  const fs::path zip = testing::write_synth_scan(dir, "scan", 10);  // 9 intervals of 1/30 s
  DeviceOptions o;
  o.rate = 1.0;
  const double real_time = play_all(*open_device("replay:" + zip.string(), o));
  o.rate = 2.0;
  const double twice = play_all(*open_device("replay:" + zip.string(), o));
  EXPECT_GE(real_time, 0.295);  // never faster than recorded
  EXPECT_GE(twice, 0.145);
  EXPECT_LT(twice, real_time);
}

TEST(Device, ALoopingReplayGoesOnNumberingAndTiming) {
  const fs::path dir = testing::make_temp_dir("device");
  const fs::path zip = testing::write_synth_scan(dir, "scan", 3);
  DeviceOptions o;
  o.rate = 0.0;
  o.loop = true;
  auto d = open_device("replay:" + zip.string(), o);
  CapturedFrame f;
  std::int64_t last_number = -1, last_time = -1;
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(d->read(f, 1000), ReadStatus::kOk);
    if (i > 0) {
      EXPECT_EQ(f.number, last_number + 1);
      EXPECT_NEAR(static_cast<double>(f.timestamp_us - last_time), 1e6 / 30, 2.0);
    }
    last_number = f.number;
    last_time = f.timestamp_us;
  }
}

TEST(Device, SynthIsTheRendererAsACamera) {
  DeviceOptions o;
  o.rate = 0.0;
  auto d = open_device("synth:tabletop", o);
  EXPECT_EQ(d->info().kind, "synth");
  CapturedFrame f;
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(d->read(f, 1000), ReadStatus::kOk);
    const CapturedFrame expected = testing::synth_frame(i);
    EXPECT_EQ(f.number, i);
    EXPECT_EQ(f.timestamp_us, std::llround(i * 1e6 / 30));
    EXPECT_EQ(f.depth_mm, expected.depth_mm);
    EXPECT_EQ(f.color, expected.color);
  }
}

TEST(Device, BadSpecsSayWhatIsExpected) {
  try {
    open_device("kinect:0");
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("replay:SCAN"));
  }
  EXPECT_THROW(open_device("synth:tabletop,colour=red"), InvalidArgument);
  EXPECT_THROW(open_device("synth:nosuchscene"), InvalidArgument);
  EXPECT_THROW(open_device("replay:"), InvalidArgument);
  EXPECT_THROW(open_device("replay:/no/such/scan.zip"), IoError);
  DeviceOptions o;
  o.rate = -1;
  EXPECT_THROW(open_device("synth:tabletop", o), InvalidArgument);
}

TEST(Device, OpenNi2WithoutACameraSaysHowToRecordWithoutOne) {
  if (!io::openni_available()) GTEST_SKIP() << "built without OpenNI2";
  if (!io::list_openni_cameras().empty()) GTEST_SKIP() << "a camera is connected";
  try {
    open_device("openni2");
    FAIL() << "opened a camera that is not there";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, ::testing::HasSubstr("no OpenNI2 camera"));
    EXPECT_THAT(m, ::testing::HasSubstr("replay:"));
    EXPECT_THAT(m, ::testing::HasSubstr("synth:"));
    EXPECT_EQ(m.find('\n'), std::string::npos);  // one line
  }
  const auto list = list_devices();
  ASSERT_GE(list.size(), 4u);
  EXPECT_EQ(list.back().spec, "synth:SCENE");
}

TEST(Device, AReplayedKinectV1ScanSaysItsColourIsNotRegistered) {
  OBJSCAN_REQUIRE_SHARED(kitchen, "7scenes-redkitchen");
  auto d = open_device("replay:" + kitchen.string());
  EXPECT_FALSE(d->info().color_registered);
  EXPECT_EQ(d->info().camera.fx, 585.0);
}

}  // namespace
}  // namespace objscan::capture
