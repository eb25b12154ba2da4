// objscan synth end to end: the Redwood zip and its ground truth read back
// through io, deterministic bytes, and clear errors.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "objscan/core/atomic_file.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "testing/testing.h"

namespace objscan::synth {
namespace {

namespace fs = std::filesystem;

// The built CLI (testing.h), empty if it does not exist.
fs::path objscan_binary() {
  const fs::path bin = objscan::testing::objscan_binary();
  return fs::exists(bin) ? bin : fs::path();
}

// Runs objscan with args; returns its exit code, its output in `log`.
int run_objscan(const std::string& args, const fs::path& log) {
  const std::string cmd = objscan_binary().string() + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

#define REQUIRE_BINARY() \
  if (objscan_binary().empty()) GTEST_SKIP() << "no objscan binary (set OBJSCAN_BINARY)"

constexpr const char* kArgs = "synth --frames 6 --width 160 --height 120 --seed 3 --speed 2";

TEST(SynthCli, WritesARedwoodScanWithItsGroundTruth) {
  REQUIRE_BINARY();
  const fs::path dir = objscan::testing::make_temp_dir("synth_cli");
  ASSERT_EQ(run_objscan(std::string(kArgs) + " -o " + (dir / "a.zip").string(), dir / "log"), 0)
      << read_file(dir / "log");
  for (const char* f : {"a.zip", "a.gt.log", "a.gt.txt", "a.synth.json", "a.intrinsic.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;

  PathOptions o;
  o.frames = 6;
  o.seed = 3;
  o.speed = 2.0;
  const Trajectory path = make_path("orbit", o);
  const auto source = io::open_frame_source(dir / "a.zip");
  EXPECT_EQ(source->frame_count(), 6u);
  EXPECT_EQ(source->camera().width, 160);
  ASSERT_TRUE(source->has_ground_truth());
  const SequenceRenderer expected(make_scene("tabletop"), path, source->camera(), NoiseOptions::carmine(),
                                  {}, 3);
  RgbdFrame frame;
  std::vector<std::int64_t> numbers;
  for (std::size_t i = 0; i < 6; ++i) {
    ASSERT_EQ(source->next(frame), io::FrameStatus::kOk) << source->message();
    numbers.push_back(frame.index);
    ASSERT_TRUE(frame.world_from_camera_gt);
    EXPECT_THAT(*frame.world_from_camera_gt,
                objscan::testing::PoseNear(path[i].world_from_camera, 1e-6, 1e-6));
    EXPECT_NEAR(frame.timestamp_s, path[i].timestamp_s, 1e-6);
    const RgbdFrame truth = expected.render(i);
    for (std::size_t p = 0; p < truth.depth_m.size(); ++p)
      ASSERT_NEAR(frame.depth_m.data()[p], truth.depth_m.data()[p], 0.0005f + 1e-6f);  // mm rounding
  }
  const Trajectory tum = io::read_tum_trajectory(dir / "a.gt.txt");
  ASSERT_EQ(tum.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_THAT(tum[i].world_from_camera, objscan::testing::PoseNear(path[i].world_from_camera, 1e-6, 1e-6));
    EXPECT_EQ(tum[i].index, numbers[i]);  // the zip's frame numbers (from 1), as .gt.log's ids
  }
}

TEST(SynthCli, SameArgumentsSameBytes) {
  REQUIRE_BINARY();
  const fs::path dir = objscan::testing::make_temp_dir("synth_cli");
  ASSERT_EQ(run_objscan(std::string(kArgs) + " -o " + (dir / "a.zip").string(), dir / "log"), 0);
  ASSERT_EQ(run_objscan(std::string(kArgs) + " -o " + (dir / "b.zip").string(), dir / "log"), 0);
  EXPECT_EQ(read_file(dir / "a.zip"), read_file(dir / "b.zip"));
  EXPECT_EQ(read_file(dir / "a.gt.txt"), read_file(dir / "b.gt.txt"));
  ASSERT_EQ(run_objscan("synth --frames 6 --width 160 --height 120 --seed 4 --speed 2 -o " +
                            (dir / "c.zip").string(), dir / "log"), 0);
  EXPECT_NE(read_file(dir / "a.zip"), read_file(dir / "c.zip"));
}

TEST(SynthCli, BadArgumentsFailWithOneClearLine) {
  REQUIRE_BINARY();
  const fs::path dir = objscan::testing::make_temp_dir("synth_cli");
  EXPECT_EQ(run_objscan("synth --scene kitchen -o " + (dir / "a.zip").string(), dir / "log"), 1);
  EXPECT_NE(read_file(dir / "log").find("known: tabletop"), std::string::npos) << read_file(dir / "log");
  EXPECT_EQ(run_objscan("synth --noise kinect2 -o " + (dir / "a.zip").string(), dir / "log"), 1);
  EXPECT_EQ(run_objscan("synth -o " + (dir / "a.txt").string(), dir / "log"), 1);
  // The wall scene's wall cuts through the tabletop orbit: the camera would be inside.
  const Scene wall = make_scene("wall");
  bool enters = false;
  for (const auto& p : make_path("orbit")) enters |= wall.sdf(p.world_from_camera.translation()) <= 0.0;
  ASSERT_TRUE(enters);
  EXPECT_EQ(run_objscan("synth --scene wall --path orbit -o " + (dir / "a.zip").string(), dir / "log"), 1);
  EXPECT_NE(read_file(dir / "log").find("inside scene 'wall'"), std::string::npos) << read_file(dir / "log");
  EXPECT_FALSE(fs::exists(dir / "a.zip"));
}

}  // namespace
}  // namespace objscan::synth
