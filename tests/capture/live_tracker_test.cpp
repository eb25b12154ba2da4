#include "objscan/capture/live_tracker.h"

#include <thread>

#include "capture_testing.h"
#include "objscan/capture/device.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

// Offers each frame once the tracker has taken the one before (no skips),
// as a fast machine would; returns the state after the last.
LiveTrackState track_all(LiveTracker& t, Device& d, int frames) {
  CapturedFrame f;
  for (int i = 0; i < frames && d.read(f, 1000) == ReadStatus::kOk; ++i) {
    t.offer(f);
    while (t.state().tracked < i + 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return t.state();
}

TEST(LiveTracker, TracksLiveFramesAndRendersTheModel) {
  DeviceOptions o;
  o.rate = 0.0;
  auto d = open_device("synth:tabletop", o);
  LiveTracker t(d->info());
  const LiveTrackState s = track_all(t, *d, 10);
  EXPECT_EQ(s.state, "tracking");
  EXPECT_EQ(s.tracked, 10);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.accepted, 10);
  EXPECT_EQ(s.message, "");
  ImageRgb8 view;
  std::uint64_t serial = 0;
  ASSERT_TRUE(t.model_view(view, serial));
  EXPECT_EQ(view.width(), 160);
  EXPECT_EQ(view.height(), 120);
  int surface = 0;
  for (int y = 0; y < view.height(); ++y)
    for (int x = 0; x < view.width(); ++x) surface += !(view(x, y) == (Rgb8{40, 40, 46}));
  EXPECT_GT(surface, 160 * 120 / 2);  // the table top fills most of the view
}

TEST(LiveTracker, FramesOfferedFasterThanItTracksAreSkippedNotQueued) {
  DeviceInfo d;
  d.camera = PinholeCamera::primesense();
  LiveTracker t(d);
  std::vector<CapturedFrame> frames;
  for (int i = 0; i < 30; ++i) frames.push_back(testing::synth_frame(i));
  for (const CapturedFrame& f : frames) t.offer(f);  // 30 frames in a few ms
  for (int i = 0; i < 500 && t.state().tracked + t.state().skipped < 30; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const LiveTrackState s = t.state();
  EXPECT_EQ(s.offered, 30);
  EXPECT_EQ(s.tracked + s.skipped, 30);  // each frame either tracked or skipped: nothing queued up
  EXPECT_GT(s.skipped, 20);
  EXPECT_EQ(s.last_frame, 29);  // the newest frame is the one tracked last
}

// The lesson of a raw Kinect v1 replay: without registering its colour (as
// objscan reconstruct does) the live tracker lost 7-Scenes at frame ~207
// (every frame); on every third frame, as here, it recovers from frame 93
// on and is lost by 213 (checked by hand with DeviceInfo::color_registered
// forced true).
TEST(LiveTracker, AReplayOfRawKinectV1ColourStaysTrackedPastFrame207) {
  OBJSCAN_REQUIRE_SHARED(kitchen, "7scenes-redkitchen");
  auto d = open_device("replay:" + kitchen.string(), DeviceOptions{0.0, false});
  ASSERT_FALSE(d->info().color_registered);
  LiveTrackerOptions o;
  o.threads = 2;
  LiveTracker t(d->info(), o);
  CapturedFrame f;
  int offered = 0;
  for (int i = 0; i <= 213 && d->read(f, 1000) == ReadStatus::kOk; i += 1) {
    if (i % 3) continue;  // a tracker at 10 fps
    t.offer(f);
    ++offered;
    while (t.state().tracked < offered) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const LiveTrackState s = t.state();
  EXPECT_EQ(s.tracked, 72);
  EXPECT_EQ(s.last_frame, 213);
  EXPECT_EQ(s.state, "tracking") << s.reason;
  EXPECT_EQ(s.restarts, 0);
  EXPECT_GE(s.accepted, 70);
}

}  // namespace
}  // namespace objscan::capture
