#include "objscan/capture/recovery.h"

#include <fstream>
#include <thread>

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "capture_testing.h"
#include "objscan/capture/recorder.h"
#include "objscan/capture/recording_folder.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/redwood_format.h"
#include "objscan/io/scan_summary.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

void write_bytes(const fs::path& p, const io::Bytes& b, std::size_t n) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

// A partial recording as a crash leaves it: frames 1-6 whole, frame 7 with
// colour only, frame 8 with its PNG cut short, a temporary file.
fs::path crashed_recording(const fs::path& dir) {
  const fs::path partial = dir / "crashed.partial";
  fs::create_directories(partial / "rgb");
  fs::create_directories(partial / "depth");
  io::Bytes jpg, png;
  for (int i = 1; i <= 8; ++i) {
    const CapturedFrame f = testing::synth_frame(i);
    const std::string base = io::redwood_name(i, f.timestamp_us, "");
    io::encode_jpeg(f.color, jpg, {90, true});
    io::encode_png_u16(f.depth_mm, png, {1, false});
    write_bytes(partial / "rgb" / (base + ".jpg"), jpg, jpg.size());
    if (i == 7) continue;
    write_bytes(partial / "depth" / (base + ".png"), png, i == 8 ? png.size() / 2 : png.size());
  }
  write_bytes(partial / "depth" / "0000009-000000300000.png.tmp", png, 100);
  RecordingSidecar s;
  s.name = "crashed";
  s.device.spec = "synth:tabletop";
  s.device.camera = PinholeCamera::primesense();
  s.frames = 5;  // as last written while it ran
  write_sidecar(dir / "crashed.recording.json", s);
  return partial;
}

TEST(RecordingRecovery, TornFramesAreDroppedAndTheRestBecomesAScan) {
  const fs::path dir = testing::make_temp_dir("recovery");
  crashed_recording(dir);
  const auto results = recover_recordings(dir);
  ASSERT_EQ(results.size(), 1u);
  const RecoveryResult& r = results[0];
  EXPECT_TRUE(r.recovered) << r.message;
  EXPECT_EQ(r.frames, 6);
  EXPECT_EQ(r.torn, 2);
  EXPECT_EQ(r.path, dir / "crashed.zip");
  EXPECT_FALSE(fs::exists(dir / "crashed.partial"));
  auto src = io::open_frame_source(r.path);
  const io::ScanSummary s = io::summarize_scan(*src, {});
  EXPECT_EQ(s.frames_ok, 6u);
  EXPECT_EQ(s.frames_bad, 0u);
  EXPECT_EQ(s.last_index, 6);
  const RecordingSidecar sc = read_sidecar(dir / "crashed.recording.json");
  EXPECT_EQ(sc.state, "recovered");
  EXPECT_EQ(sc.frames, 6);
  EXPECT_EQ(sc.torn_frames, 2);
  EXPECT_THAT(sc.stop_detail, ::testing::HasSubstr("6 complete frames kept, 2 incomplete dropped"));
  EXPECT_TRUE(recover_recordings(dir).empty());  // nothing left to do
}

TEST(RecordingRecovery, ALiveRecordingIsLeftAlone) {
  const fs::path dir = testing::make_temp_dir("recovery");
  DeviceInfo d;
  d.camera = PinholeCamera::primesense();
  RecorderOptions o;
  o.folder = dir;
  o.name = "live";
  o.min_free_bytes = 1 << 20;
  Recorder rec(d, o);
  rec.push(testing::synth_frame(1));
  const auto results = recover_recordings(dir);  // a second app starting while this one records
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].live);
  EXPECT_FALSE(results[0].recovered);
  EXPECT_TRUE(fs::is_directory(dir / "live.partial"));
  rec.push(testing::synth_frame(2));
  rec.stop();
  EXPECT_EQ(rec.wait().frames_written, 2);
  EXPECT_TRUE(fs::exists(dir / "live.zip"));
}

TEST(RecordingRecovery, ARecordingWithoutACompleteFrameIsRemoved) {
  const fs::path dir = testing::make_temp_dir("recovery");
  fs::create_directories(dir / "empty.partial" / "rgb");
  fs::create_directories(dir / "empty.partial" / "depth");
  const auto results = recover_recordings(dir);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].recovered);
  EXPECT_FALSE(fs::exists(dir / "empty.partial"));
}

// objscan record killed with SIGKILL while it writes, then recovered: every
// frame whose two files were in place is kept, and reads.
TEST(RecordingRecovery, KillMinus9MidRecordingThenTheNextStartRecoversEveryCompleteFrame) {
  const fs::path dir = testing::make_temp_dir("recovery");
  const fs::path scan = testing::write_synth_scan(dir, "source", 90);
  const fs::path out = dir / "out";
  const std::string binary = testing::objscan_binary().string();
  const std::string device = "replay:" + scan.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(binary.c_str(), binary.c_str(), "record", "--device", device.c_str(), "--no-window", "-o", out.c_str(),
          "--name", "killed", "--min-free-mb", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path depth = out / "killed.partial" / "depth";
  for (int i = 0; i < 1000 && testing::count_files(depth, ".png") < 25; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_TRUE(fs::is_directory(out / "killed.partial")) << "it finished before the kill";
  // The frames complete at the kill: both files under their final names.
  int complete = 0;
  for (const auto& e : fs::directory_iterator(depth)) {
    const std::string base = e.path().stem().string();
    complete += e.path().extension() == ".png" && fs::exists(out / "killed.partial" / "rgb" / (base + ".jpg"));
  }
  EXPECT_GE(complete, 20);
  EXPECT_LT(complete, 90);
  // The next start of objscan record finishes it by itself before recording anew.
  const testing::CliRun next =
      testing::run_objscan("record --device " + device + " --no-window --frames 3 --name next -o " + out.string());
  EXPECT_EQ(next.code, 0) << next.out;
  EXPECT_THAT(next.out, ::testing::HasSubstr(fmt::format("killed: recovered {} frames", complete)));
  auto src = io::open_frame_source(out / "killed.zip");
  const io::ScanSummary s = io::summarize_scan(*src, {});
  EXPECT_EQ(s.frames_ok, static_cast<std::size_t>(complete));
  EXPECT_EQ(s.frames_bad, 0u);
  EXPECT_EQ(s.first_index, 1);
  EXPECT_EQ(s.missing_count, 0u);  // frames 1..N, the torn last one (if any) dropped
  EXPECT_EQ(read_sidecar(out / "killed.recording.json").state, "recovered");
  EXPECT_TRUE(fs::exists(out / "next.zip"));
  const testing::CliRun info = testing::run_objscan("info " + (out / "killed.zip").string());
  EXPECT_EQ(info.code, 0) << info.out;
}

TEST(RecordingRecovery, RecoverCommandFinishesAFolderAndSaysWhatItDid) {
  const fs::path dir = testing::make_temp_dir("recovery");
  crashed_recording(dir);
  const testing::CliRun r = testing::run_objscan("record --recover " + dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("crashed: recovered 6 frames"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("2 incomplete dropped"));
  EXPECT_TRUE(fs::exists(dir / "crashed.zip"));
}

}  // namespace
}  // namespace objscan::capture
