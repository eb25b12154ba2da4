#include "objscan/capture/session.h"

#include <thread>

#include "capture_testing.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

SessionOptions view_only() {
  SessionOptions s;
  s.live_tracking = false;
  s.recorder.min_free_bytes = 1 << 20;
  return s;
}

// The view is the colour code of the newest camera frame, with its number
// and centre distance; a recording played back takes its place until it ends.
TEST(Session, TheViewShowsTheCameraThenARecordingPlayedBack) {
  const fs::path dir = testing::make_temp_dir("session");
  const fs::path scan = testing::write_synth_scan(dir, "played", 4);
  SessionOptions o = view_only();
  o.recorder.folder = dir / "rec";
  Session session(open_device("synth:tabletop", DeviceOptions{1.0, false}), o);
  ViewFrame v;
  for (int i = 0; i < 500 && !session.latest_view(v); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(v.number, 0);
  EXPECT_FALSE(v.playback);
  EXPECT_EQ(v.coded.width(), 640);
  ImageRgb8 expected;
  render_live_view(testing::synth_frame(static_cast<int>(v.number)), LiveViewOptions{}, expected);
  if (v.number < 12) {  // the frames the test renders itself
    EXPECT_EQ(v.coded, expected);
  }
  EXPECT_TRUE(v.centre.median_m.has_value());
  session.play(scan);
  std::vector<std::int64_t> played;
  bool back_to_live = false;
  for (int i = 0; i < 1000 && !back_to_live; ++i) {
    if (session.latest_view(v)) {
      if (v.playback && (played.empty() || played.back() != v.number)) played.push_back(v.number);
      back_to_live = !v.playback && !played.empty();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(back_to_live);
  // The recording's own frame numbers, in order, from the first to the last
  // (a loaded machine may replace a view before it is looked at).
  ASSERT_FALSE(played.empty());
  EXPECT_EQ(played.front(), 1);
  EXPECT_EQ(played.back(), 4);
  EXPECT_TRUE(std::is_sorted(played.begin(), played.end()));
  EXPECT_FALSE(session.status().playing_back);
  EXPECT_FALSE(fs::exists(dir / "rec"));  // nothing was recorded
}

TEST(Session, ARecordingStopsAfterItsFramesAndTheNextOneGetsANewName) {
  const fs::path dir = testing::make_temp_dir("session");
  SessionOptions o = view_only();
  o.live_view = false;
  o.recorder.folder = dir;
  o.recorder.name = "take";
  o.max_frames = 5;
  Session session(open_device("synth:tabletop", DeviceOptions{0.0, false}), o);
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(session.start_recording()) << session.status().start_error;
    while (session.recording()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  session.wait_idle();
  const auto done = session.take_finished();
  ASSERT_EQ(done.size(), 2u);
  EXPECT_EQ(done[0].frames_written, 5);
  EXPECT_EQ(done[1].frames_written, 5);
  EXPECT_EQ(done[0].stop_reason, "frames");
  EXPECT_TRUE(fs::exists(dir / "take.zip"));
  EXPECT_TRUE(fs::exists(dir / "take-2.zip"));
}

}  // namespace
}  // namespace objscan::capture
