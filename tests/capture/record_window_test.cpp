// objscan record's window, as a real window under Xvfb: screenshots (the
// whole window, with a sidecar naming the frame shown) checked pixel by
// pixel, and a script of key presses driving both modes.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "capture_testing.h"
#include "objscan/capture/device.h"
#include "objscan/capture/live_view.h"
#include "objscan/capture/sidecar.h"
#include "objscan/core/atomic_file.h"
#include "objscan/dataset/catalog.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/image_codec.h"

namespace objscan::capture {
namespace {

namespace fs = std::filesystem;

#ifndef OBJSCAN_RECORD_WINDOW
#define OBJSCAN_REQUIRE_WINDOW() GTEST_SKIP() << "objscan was built without its window (GLFW, OpenGL, Dear ImGui)"
#else
#define OBJSCAN_REQUIRE_WINDOW() (void)0
#endif

struct Shot {
  ImageRgb8 image;
  nlohmann::json info;
};

Shot read_shot(const fs::path& png) {
  Shot s;
  io::read_color_image(png, s.image);
  s.info = nlohmann::json::parse(read_file(png.string() + ".json"));
  return s;
}

testing::CliRun run_window(const testing::Display& d, const std::string& args) {
  return testing::run_objscan("record " + args, d.prefix);
}

bool is_red(Rgb8 c) { return c.r > 200 && c.g < 70 && c.b < 70; }

TEST(RecordWindow, TheLiveViewIsRedExactlyWhereTheDepthIsBeyondTwoMetres) {
  OBJSCAN_REQUIRE_WINDOW();
  OBJSCAN_REQUIRE_DISPLAY(display);
  const fs::path dir = testing::make_temp_dir("record_window");
  const fs::path png = dir / "capture.png";
  const testing::CliRun r = run_window(display, "--device synth:tabletop --no-tracking -o " + (dir / "rec").string() +
                                                    " --screenshot " + png.string() + " --after-frames 40");
  ASSERT_EQ(r.code, 0) << r.out;
  const Shot shot = read_shot(png);
  EXPECT_EQ(shot.info["mode"], "capture");
  const std::int64_t number = shot.info["frame"]["number"];
  ASSERT_GE(number, 0) << "no camera frame was shown";
  const int x0 = shot.info["view"]["x"], y0 = shot.info["view"]["y"];
  ASSERT_EQ(shot.info["view"]["width"], 640);
  // The frame the window showed, from the same synthetic camera.
  auto d = open_device("synth:tabletop", DeviceOptions{0.0, false});
  CapturedFrame f;
  do ASSERT_EQ(d->read(f, 1000), ReadStatus::kOk);
  while (f.number < number);
  const DepthThresholds t = thresholds(LiveViewOptions{});
  int wrong = 0, red = 0, red_not_far = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const Rgb8 seen = shot.image(x0 + x, y0 + y);
      wrong += !(seen == code_pixel(f.color(x, y), f.depth_mm(x, y), t));
      const bool far = f.depth_mm(x, y) > 2000;
      red += far;
      red_not_far += !far && seen == tint(f.color(x, y), kFarTint);
    }
  EXPECT_EQ(wrong, 0) << "of 640x480 pixels, frame " << number;
  EXPECT_GT(red, 5000);  // the floor beyond 2 m
  EXPECT_EQ(red_not_far, 0);
}

TEST(RecordWindow, SpaceRecordsAndTabListsTheRecording) {
  OBJSCAN_REQUIRE_WINDOW();
  OBJSCAN_REQUIRE_DISPLAY(display);
  const fs::path dir = testing::make_temp_dir("record_window");
  const fs::path out = dir / "rec";
  const fs::path script = dir / "script.txt";
  write_file_atomic(script, fmt::format("20 space\n60 screenshot {0}/recording.png\n61 space\n62 wait\n63 tab\n"
                                        "70 screenshot {0}/list.png\n71 quit\n",
                                        dir.string()));
  const testing::CliRun r = run_window(
      display, "--device synth:tabletop --no-tracking --name win -o " + out.string() + " --script " + script.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const Shot rec = read_shot(dir / "recording.png");
  EXPECT_TRUE(rec.info["recording"].get<bool>());
  // The recording indicator: a red frame around the view.
  EXPECT_TRUE(is_red(rec.image(4, 250))) << int(rec.image(4, 250).r) << "," << int(rec.image(4, 250).g);
  EXPECT_TRUE(is_red(rec.image(300, 4)));
  const Shot list = read_shot(dir / "list.png");
  EXPECT_EQ(list.info["mode"], "recordings");
  EXPECT_FALSE(list.info["recording"].get<bool>());
  EXPECT_FALSE(is_red(list.image(4, 250)));
  EXPECT_THAT(list.info["recordings_listed"].get<std::vector<std::string>>(), ::testing::Contains("win"));
  auto src = io::open_frame_source(out / "win.zip");
  EXPECT_GT(src->frame_count().value_or(0), 0u);
  EXPECT_EQ(read_sidecar(out / "win.recording.json").dropped(), 0);
}

TEST(RecordWindow, TheRecordingsModeReconstructsCatalogsTrashesAndRestores) {
  OBJSCAN_REQUIRE_WINDOW();
  OBJSCAN_REQUIRE_DISPLAY(display);
  const fs::path dir = testing::make_temp_dir("record_window");
  const fs::path scan = testing::write_synth_scan(dir, "source", 12);
  {
    dataset::Catalog c = dataset::Catalog::create(dir / "ds");
    c.add_category("mug");
  }
  const fs::path out = dir / "rec";
  const fs::path script = dir / "script.txt";
  // The recording stops by itself after 12 frames of the looping replay.
  write_file_atomic(script, fmt::format("5 space\n6 wait\n7 tab\n8 m\n9 category mug\n10 r\n11 wait\n12 a\n13 wait\n"
                                        "14 screenshot {0}/recordings.png\n15 delete\n16 t\n17 u\n18 t\n19 quit\n",
                                        dir.string()));
  const testing::CliRun r =
      run_window(display, "--device replay:" + scan.string() + " --loop --frames 12 --no-tracking --name w --dataset " +
                              (dir / "ds").string() + " -o " + out.string() + " --script " + script.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const RecordingSidecar s = read_sidecar(out / "w.recording.json");
  EXPECT_EQ(s.frames, 12);
  EXPECT_EQ(s.mode, "stationary");
  EXPECT_EQ(s.category, "mug");
  const nlohmann::json report = nlohmann::json::parse(read_file(out / "w.reconstruction" / "report.json"));
  EXPECT_EQ(report["frames"]["read"], 12);
  dataset::Catalog c = dataset::Catalog::open(dir / "ds");
  const auto added = c.find_scan("w");
  ASSERT_TRUE(added.has_value());
  EXPECT_EQ(added->category, "mug");
  EXPECT_TRUE(fs::exists(out / "w.zip"));  // back from the trash
  EXPECT_FALSE(fs::exists(out / "trash" / "w.zip"));
  const Shot shot = read_shot(dir / "recordings.png");
  EXPECT_EQ(shot.info["mode"], "recordings");
}

}  // namespace
}  // namespace objscan::capture
