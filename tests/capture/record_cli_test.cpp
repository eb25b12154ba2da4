// objscan record headless: what a script or a server runs.
#include "capture_testing.h"
#include "objscan/capture/sidecar.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/scan_summary.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

TEST(RecordCli, ListsTheDevices) {
  const testing::CliRun r = testing::run_objscan("record --list-devices");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("openni2"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("replay:SCAN"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("synth:SCENE"));
}

TEST(RecordCli, RecordsNFramesHeadlessFromASyntheticCamera) {
  const fs::path dir = testing::make_temp_dir("record_cli");
  const testing::CliRun r =
      testing::run_objscan("record --device synth:tabletop --rate 0 --no-window --frames 12 -o " + dir.string() +
                           " --name s --layout folder --report " + (dir / "report.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("12 frames"));
  auto src = io::open_frame_source(dir / "s");
  EXPECT_EQ(io::summarize_scan(*src, {}).frames_ok, 12u);
  EXPECT_TRUE(fs::exists(dir / "report.json"));
  const RecordingSidecar sc = read_sidecar(dir / "s.recording.json");
  EXPECT_EQ(sc.stop_reason, "frames");
  EXPECT_EQ(sc.device.spec, "synth:tabletop");
}

TEST(RecordCli, AFailingDiskEndsWithExitFourAndKeepsTheFrames) {
  const fs::path dir = testing::make_temp_dir("record_cli");
  const testing::CliRun r = testing::run_objscan(
      "record --device synth:tabletop --rate 0 --no-window --frames 30 --encoders 1 --inject-fail-after-files 9 -o " +
      dir.string() + " --name s");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("write failed"));
  auto src = io::open_frame_source(dir / "s.zip");
  EXPECT_EQ(io::summarize_scan(*src, {}).frames_ok, 4u);  // 9 files written: 4 whole frames and a lone depth
}

TEST(RecordCli, NoCameraIsOneLineSayingWhatToDoInstead) {
  const testing::CliRun list = testing::run_objscan("record --list-devices");
  if (list.out.find("openni2:") != std::string::npos) GTEST_SKIP() << "a camera is connected";
  const fs::path dir = testing::make_temp_dir("record_cli");
  const testing::CliRun r = testing::run_objscan("record --no-window -o " + dir.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("--device replay:SCAN"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

}  // namespace
}  // namespace objscan::capture
