// reconstruct --pipeline hifi on a subset of a scan (--stride, --first): the
// fragments hold the selected frames under their own numbers, both readings
// of the scan (stage 1 and stage 5, after FrameSource::reset) see the same
// subset, and another subset is another input (no stage is reused).
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/trajectory_io.h"
#include "testing/testing.h"

namespace objscan::hifi {
namespace {

namespace fs = std::filesystem;
using objscan::testing::CliRun;
using objscan::testing::run_objscan;

nlohmann::json report_of(const fs::path& out) { return nlohmann::json::parse(read_file(out / "report.json")); }

std::vector<std::int64_t> numbers(const Trajectory& t) {
  std::vector<std::int64_t> n;
  for (const StampedPose& p : t) n.push_back(p.index);
  return n;
}

std::vector<std::int64_t> range(std::int64_t first, std::int64_t last, std::int64_t step) {
  std::vector<std::int64_t> n;
  for (std::int64_t k = first; k <= last; k += step) n.push_back(k);
  return n;
}

TEST(HifiCliFrames, SubsetKeepsFrameNumbersAndIsItsOwnInput) {
  if (!fs::exists(objscan::testing::objscan_binary())) GTEST_SKIP() << "objscan is not built";
  const fs::path dir = objscan::testing::make_temp_dir("hifi_cli_frames");
  const fs::path scan = dir / "scan.zip", out = dir / "out";
  CliRun r = run_objscan("synth --frames 40 --speed 0.15 --width 320 --height 240 --noise carmine -o " + scan.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string hifi = "reconstruct " + scan.string() +
                           " --pipeline hifi --voxel 0.01 --fragment-frames 10 --scene-voxel 0.03 --no-mesh -o " +
                           out.string();
  // Frames 3, 5, ..., 39 (of 1..40): 19 frames, two fragments sharing frame 21.
  r = run_objscan(hifi + " --stride 2 --first 3");
  ASSERT_EQ(r.code, 0) << r.out;
  nlohmann::json report = report_of(out);
  EXPECT_EQ(report["input"]["frames"], nlohmann::json({{"stride", 2}, {"first", 3}, {"last", nullptr}}));
  EXPECT_EQ(report["input"]["frame_count"], 19);
  ASSERT_EQ(report["fragments"].size(), 2u);
  EXPECT_EQ(report["fragments"][0]["first_frame"], 3);
  EXPECT_EQ(report["fragments"][1]["last_frame"], 39);
  EXPECT_EQ(numbers(io::read_log_trajectory(out / "trajectory.log")), range(3, 39, 2));
  EXPECT_EQ(numbers(io::read_tum_trajectory(out / "trajectory.txt")), range(3, 39, 2));
  for (const char* est : {"trajectory.txt", "trajectory.log"}) {
    r = run_objscan("eval traj --gt " + scan.string() + " --est " + (out / est).string() + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto e = nlohmann::json::parse(r.out);
    EXPECT_EQ(e["matched_frames"]["same_index"], 19) << est;
    EXPECT_LT(e["ate_m"]["rmse"].get<double>(), 0.01) << est;
  }
  // Another subset of as many frames (4, 6, ..., 40) into the same folder:
  // another input, nothing reused.
  r = run_objscan(hifi + " --stride 2 --first 4");
  ASSERT_EQ(r.code, 0) << r.out;
  report = report_of(out);
  EXPECT_EQ(report["input"]["frame_count"], 19);
  EXPECT_TRUE(report["reused"]["fragments"].empty()) << report["reused"];
  EXPECT_EQ(numbers(io::read_log_trajectory(out / "trajectory.log")), range(4, 40, 2));
  // The same subset again: resumed whole.
  r = run_objscan(hifi + " --stride 2 --first 4");
  ASSERT_EQ(r.code, 0) << r.out;
  report = report_of(out);
  EXPECT_EQ(report["reused"]["fragments"].size(), report["fragments"].size());
  EXPECT_EQ(report["reused"]["integration"], true);
}

}  // namespace
}  // namespace objscan::hifi
