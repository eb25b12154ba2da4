#include "objscan/capture/recorder.h"

#include <atomic>
#include <future>
#include <thread>

#include <fmt/format.h>

#include "capture_testing.h"
#include "objscan/capture/session.h"
#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/scan_summary.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

DeviceInfo synth_info() {
  DeviceInfo d;
  d.spec = "synth:tabletop";
  d.kind = "synth";
  d.camera = PinholeCamera::primesense();
  return d;
}

RecorderOptions options_in(const fs::path& dir, const std::string& name = "rec") {
  RecorderOptions o;
  o.folder = dir;
  o.name = name;
  o.min_free_bytes = 1 << 20;
  o.app = "objscan test";
  return o;
}

// Records a whole scan from a lock-step replay through a session, as `objscan record --no-window` does.
RecorderStats record_replay(const fs::path& scan, const fs::path& out, const std::string& layout = "zip") {
  DeviceOptions d;
  d.rate = 0.0;
  SessionOptions s;
  s.recorder = options_in(out);
  s.recorder.layout = layout;
  s.live_view = false;
  s.live_tracking = false;
  Session session(open_device("replay:" + scan.string(), d), s);
  EXPECT_TRUE(session.start_recording());
  while (session.recording()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  session.wait_idle();
  const auto done = session.take_finished();
  EXPECT_EQ(done.size(), 1u);
  return done.empty() ? RecorderStats{} : done.front();
}

double mean_abs_difference(const ImageRgb8& a, const ImageRgb8& b) {
  double sum = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      sum += std::abs(a(x, y).r - b(x, y).r) + std::abs(a(x, y).g - b(x, y).g) + std::abs(a(x, y).b - b(x, y).b);
  return sum / (3.0 * a.width() * a.height());
}

// Every frame of `recording` is its source's: numbers, times, depth bit for bit, colour within JPEG error.
void expect_same_frames(const fs::path& source, const fs::path& recording) {
  auto a = io::open_frame_source(source);
  auto b = io::open_frame_source(recording);
  EXPECT_TRUE(a->camera() == b->camera());
  EXPECT_EQ(a->color_registered(), b->color_registered());
  RgbdFrame fa, fb;
  std::size_t n = 0;
  for (;; ++n) {
    const io::FrameStatus sa = a->next(fa), sb = b->next(fb);
    ASSERT_EQ(sa, sb) << "frame " << n;
    if (sa == io::FrameStatus::kEnd) break;
    ASSERT_EQ(sa, io::FrameStatus::kOk);
    EXPECT_EQ(fa.index, fb.index);
    if (a->has_timestamps()) {
      EXPECT_EQ(std::llround(fa.timestamp_s * 1e6), std::llround(fb.timestamp_s * 1e6));
    }
    ASSERT_EQ(fa.depth_m, fb.depth_m) << "depth of frame " << fa.index << " differs";
    EXPECT_LT(mean_abs_difference(fa.color, fb.color), 3.0) << "frame " << fa.index;
  }
  EXPECT_GT(n, 0u);
}

TEST(Recorder, ARecordingFromReplayEqualsItsSourceFrameForFrame) {
  const fs::path dir = testing::make_temp_dir("recorder");
  const fs::path scan = testing::write_synth_scan(dir, "source", 20);
  const RecorderStats r = record_replay(scan, dir / "out");
  EXPECT_EQ(r.frames_written, 20);
  EXPECT_EQ(r.dropped(), 0);
  EXPECT_EQ(r.stop_reason, "device ended");
  ASSERT_EQ(r.result, dir / "out" / "rec.zip");
  EXPECT_FALSE(fs::exists(dir / "out" / "rec.partial"));
  expect_same_frames(scan, r.result);
  const RecordingSidecar s = read_sidecar(dir / "out" / "rec.recording.json");
  EXPECT_EQ(s.state, "complete");
  EXPECT_EQ(s.frames, 20);
  EXPECT_EQ(s.first_frame, 1);
  EXPECT_EQ(s.last_frame, 20);
  EXPECT_EQ(s.device.kind, "replay");
  EXPECT_TRUE(s.device.color_registered);
  const testing::CliRun info = testing::run_objscan("info " + r.result.string());
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_THAT(info.out, ::testing::HasSubstr("20 read (20 ok, 0 bad)"));
}

TEST(Recorder, AReplayOfRawKinectColourIsRecordedAsUnregisteredAndReadBackSo) {
  OBJSCAN_REQUIRE_SHARED(kitchen, "7scenes-redkitchen");
  const fs::path dir = testing::make_temp_dir("recorder");
  // 30 frames are enough to check the round trip; the reader takes the rest as it comes.
  const fs::path part = dir / "kitchen";
  fs::create_directories(part);
  for (int i = 0; i < 30; ++i)
    for (const char* kind : {"color.jpg", "depth.png", "pose.txt"}) {
      const std::string f = fmt::format("frame-{:06d}.{}", i, kind);
      if (fs::exists(kitchen / f)) fs::create_symlink(kitchen / f, part / f);
    }
  fs::create_symlink(kitchen / "camera-intrinsics.txt", part / "camera-intrinsics.txt");
  if (!fs::exists(kitchen / "frame-000000.color.jpg")) GTEST_SKIP() << "unexpected 7-Scenes layout";
  const RecorderStats r = record_replay(part, dir / "out");
  EXPECT_EQ(r.frames_written, 30);
  auto back = io::open_frame_source(r.result);
  EXPECT_FALSE(back->color_registered());  // from the recording's sidecar
  EXPECT_EQ(back->camera().fx, 585.0);     // from its intrinsics sidecar
  expect_same_frames(part, r.result);
}

TEST(Recorder, TheFolderLayoutIsAScanToo) {
  const fs::path dir = testing::make_temp_dir("recorder");
  const fs::path scan = testing::write_synth_scan(dir, "source", 5);
  const RecorderStats r = record_replay(scan, dir / "out", "folder");
  ASSERT_EQ(r.result, dir / "out" / "rec");
  EXPECT_TRUE(fs::is_directory(r.result));
  EXPECT_FALSE(fs::exists(r.result / ".lock"));
  expect_same_frames(scan, r.result);
}

TEST(Recorder, DeviceFrameNumberGapsAreCountedAsDeviceDrops) {
  const fs::path dir = testing::make_temp_dir("recorder");
  Recorder rec(synth_info(), options_in(dir));
  for (int n : {1, 2, 5, 6, 6, 9}) {  // 3, 4, 7, 8 missing; 6 twice
    CapturedFrame f = testing::synth_frame(n);
    rec.push(f);
  }
  rec.stop();
  const RecorderStats s = rec.wait();
  EXPECT_EQ(s.frames_written, 5);
  EXPECT_EQ(s.dropped_device, 5);  // four missing numbers and one that went back
  const RecordingSidecar sc = read_sidecar(dir / "rec.recording.json");
  EXPECT_EQ(sc.dropped_device, 5);
  auto src = io::open_frame_source(s.result);
  const io::ScanSummary sum = io::summarize_scan(*src, {});
  EXPECT_EQ(sum.missing_count, 4u);  // the gaps show in the scan as missing frame numbers
}

TEST(Recorder, ASlowDiskDropsFramesCountedInTheSidecarAndMissingInTheScan) {
  const fs::path dir = testing::make_temp_dir("recorder");
  RecorderHooks h;
  h.write_file = [](const fs::path& f, std::string_view b) {
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
    write_whole_file(f, b);
  };
  RecorderOptions o = options_in(dir);
  o.encoders = 1;
  o.queue_frames = 3;
  Recorder rec(synth_info(), o, h);
  const CapturedFrame base = testing::synth_frame(0);
  CapturedFrame f = base;
  int refused = 0;
  for (int i = 0; i < 30; ++i) {  // 30 Hz, a frame takes 80 ms to write
    f.number = i + 1;
    f.timestamp_us = i * 33333;
    refused += !rec.push(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(33));
  }
  rec.stop();
  const RecorderStats s = rec.wait();
  EXPECT_GT(s.dropped_queue, 10);
  EXPECT_EQ(s.dropped_queue, refused);
  EXPECT_EQ(s.frames_written + s.dropped_queue, 30);
  const RecordingSidecar sc = read_sidecar(dir / "rec.recording.json");
  EXPECT_EQ(sc.dropped_queue, s.dropped_queue);
  EXPECT_EQ(sc.frames, s.frames_written);
  auto src = io::open_frame_source(s.result);
  EXPECT_EQ(io::summarize_scan(*src, {}).frames_ok, static_cast<std::size_t>(s.frames_written));
}

TEST(Recorder, AFailingDiskStopsTheRecordingAndKeepsWhatWasWritten) {
  const fs::path dir = testing::make_temp_dir("recorder");
  RecorderHooks h;
  auto files = std::make_shared<std::atomic<int>>(0);
  h.write_file = [files](const fs::path& f, std::string_view b) {
    const bool sidecar = f.extension() == ".json";
    if (!sidecar && ++*files > 11) throw IoError(f.string() + ": write failed: No space left on device (injected)");
    write_whole_file(f, b);
  };
  RecorderOptions o = options_in(dir);
  o.encoders = 1;  // files in frame order: depth then colour, so the 11th is frame 6's depth
  Recorder rec(synth_info(), o, h);
  for (int i = 1; i <= 10; ++i) {
    while (!rec.queue_has_room() && !rec.stopping()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    rec.push(testing::synth_frame(i));
  }
  for (int i = 0; i < 500 && !rec.stopping(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(rec.stopping());  // it stopped itself
  const RecorderStats s = rec.wait();
  EXPECT_EQ(s.stop_reason, "write failed");
  EXPECT_THAT(s.stop_detail, ::testing::HasSubstr("No space left"));
  EXPECT_FALSE(s.failed);
  EXPECT_EQ(s.frames_written, 5);
  auto src = io::open_frame_source(s.result);
  const io::ScanSummary sum = io::summarize_scan(*src, {});
  EXPECT_EQ(sum.frames_ok, 5u);
  EXPECT_EQ(sum.last_index, 5);
}

TEST(Recorder, ADiskNearlyFullStopsBeforeItIsFull) {
  const fs::path dir = testing::make_temp_dir("recorder");
  auto written = std::make_shared<std::atomic<std::int64_t>>(0);
  const std::int64_t margin = 64 << 20, room = 6 << 20;  // 6 MB above the margin: ~30 frames, ~1 s
  RecorderHooks h;
  h.write_file = [written](const fs::path& f, std::string_view b) {
    write_whole_file(f, b);
    *written += static_cast<std::int64_t>(b.size());
  };
  // A disk with `room` bytes free above the margin when the recording starts.
  h.free_bytes = [written, margin, room](const fs::path&) {
    return static_cast<std::uint64_t>(std::max<std::int64_t>(0, margin + room - *written));
  };
  RecorderOptions o = options_in(dir);
  o.min_free_bytes = static_cast<std::uint64_t>(margin);
  o.monitor_interval_s = 0.02;
  Recorder rec(synth_info(), o, h);
  std::optional<double> minutes;
  for (int i = 1; i <= 300 && !rec.stopping(); ++i) {
    rec.push(testing::synth_frame(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(33));
    if (const auto m = rec.stats().minutes_left) minutes = m;
  }
  const RecorderStats s = rec.wait();
  EXPECT_EQ(s.stop_reason, "disk full");
  EXPECT_TRUE(minutes.has_value());  // shown while it recorded
  EXPECT_GT(s.frames_written, 3);
  EXPECT_LT(s.frames_written, 60);
  // No room for a zip beside the frames: the recording stays a folder, and says so.
  EXPECT_TRUE(fs::is_directory(s.result));
  EXPECT_THAT(read_sidecar(dir / "rec.recording.json").stop_detail, ::testing::HasSubstr("kept as a folder"));
  auto src = io::open_frame_source(s.result);
  EXPECT_EQ(io::summarize_scan(*src, {}).frames_ok, static_cast<std::size_t>(s.frames_written));
}

// stop() while push() copies a frame in: every encoder must still see the end
// (a lost wake-up once left an encoder waiting for ever, and the recording
// never finished).
TEST(Recorder, StoppingWhileFramesArePushedAlwaysFinishes) {
  const fs::path dir = testing::make_temp_dir("recorder");
  const CapturedFrame frame = testing::synth_frame(0);
  for (int trial = 0; trial < 8; ++trial) {
    RecorderOptions o = options_in(dir, fmt::format("t{}", trial));
    o.queue_frames = 200;  // never full: the pusher is always copying a frame in
    o.layout = "folder";
    Recorder rec(synth_info(), o);
    std::atomic<bool> go{true};
    std::thread pusher([&] {
      CapturedFrame f = frame;
      for (std::int64_t n = 1; go; ++n) {
        f.number = n;
        rec.push(f);
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5 + trial));
    rec.stop();
    auto done = std::async(std::launch::async, [&] { return rec.wait(); });
    const bool finished = done.wait_for(std::chrono::seconds(60)) == std::future_status::ready;
    go = false;
    pusher.join();
    if (!finished) {  // the waiting thread can never be joined: end the process as a failure
      std::fprintf(stderr, "trial %d: the recording never finished\n", trial);
      std::_Exit(1);
    }
    EXPECT_EQ(done.get().frames_written, rec.stats().frames_pushed);
  }
}

TEST(Recorder, ItDoesNotStartWithoutFreeSpace) {
  const fs::path dir = testing::make_temp_dir("recorder");
  RecorderHooks h;
  h.free_bytes = [](const fs::path&) { return std::uint64_t{1000}; };
  try {
    Recorder rec(synth_info(), options_in(dir), h);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("MB free"));
  }
  EXPECT_FALSE(fs::exists(dir / "rec.partial"));
}

TEST(Recorder, ARecordingIsNeverOverwritten) {
  const fs::path dir = testing::make_temp_dir("recorder");
  for (int k = 0; k < 3; ++k) {
    Recorder rec(synth_info(), options_in(dir));
    rec.push(testing::synth_frame(1));
    rec.stop();
    rec.wait();
  }
  EXPECT_TRUE(fs::exists(dir / "rec.zip"));
  EXPECT_TRUE(fs::exists(dir / "rec-2.zip"));
  EXPECT_TRUE(fs::exists(dir / "rec-3.zip"));
  EXPECT_TRUE(fs::exists(dir / "rec-3.recording.json"));
}

}  // namespace
}  // namespace objscan::capture
