// objscan reconstruct --pipeline hifi through the CLI: errors, and the
// ICL-NUIM living room (211 frames) end to end against Open3D's trajectory.
#include <chrono>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/ply.h"
#include "objscan/io/redwood_writer.h"
#include "objscan/io/trajectory_io.h"
#include "hifi/hifi_testing.h"
#include "testing/testing.h"

namespace objscan::hifi {
namespace {

namespace fs = std::filesystem;
using objscan::testing::run_objscan;

TEST(HifiCli, BadInputIsOneLineAndNoMesh) {
  const fs::path dir = objscan::testing::make_temp_dir("hifi_cli");
  const fs::path missing = dir / "no-such-scan";
  objscan::testing::CliRun r =
      run_objscan("reconstruct " + missing.string() + " --pipeline hifi -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("no-such-scan"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(dir / "out" / "mesh.ply"));

  r = run_objscan("reconstruct " + dir.string() + " --pipeline hifi --fragment-frames 1 -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("frames_per_fragment"));
  EXPECT_FALSE(fs::exists(dir / "out" / "mesh.ply"));

  r = run_objscan("reconstruct " + dir.string() + " --pipeline slow -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.out;
}

// A scan that loses tracking (eleven blank frames, 0.37 s: --recovery 0.2
// gives up before they end) and registration that accepts nothing
// (--loop-min-overlap beyond any overlap): the fragments after the gap
// cannot be placed. Exit 3,
// one message saying so, mesh.partial.ply and no mesh.ply, a trajectory
// without the unplaced frames.
TEST(HifiCli, UnplacedFragmentsExitThreeWithAPartialMesh) {
  const fs::path dir = objscan::testing::make_temp_dir("hifi_cli_lost");
  constexpr std::size_t kFrames = 40, kGap = 10, kGapEnd = 21;
  {
    synth::PathOptions p = testing::closed_orbit(kFrames);
    p.speed = static_cast<double>(kFrames) / 117.0;  // synth_test's motion per frame
    pipeline::testing::SynthSource synth("tabletop", "orbit", p);
    testing::BlankedSource src(synth, kGap, kGapEnd);
    io::RedwoodWriter writer(dir / "scan.zip", src.camera());
    RgbdFrame frame;
    while (src.next(frame) == io::FrameStatus::kOk) writer.add(frame);
    writer.close();
  }
  fs::create_directories(dir / "out");
  write_file_atomic(dir / "out" / "mesh.ply", "a stale mesh of an earlier run");
  const objscan::testing::CliRun r =
      run_objscan("reconstruct " + (dir / "scan.zip").string() +
                  " --pipeline hifi --voxel 0.01 --fragment-frames 15 --scene-voxel 0.03 --loop-min-overlap 1000 "
                  "--recovery 0.2 -o " +
                  (dir / "out").string());
  ASSERT_EQ(r.code, 3) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("could not be placed"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("mesh.partial.ply"));
  EXPECT_FALSE(fs::exists(dir / "out" / "mesh.ply"));
  EXPECT_GT(io::read_ply_info(dir / "out" / "mesh.partial.ply").face_count, 1000u);
  const auto report = nlohmann::json::parse(read_file(dir / "out" / "report.json"));
  EXPECT_EQ(report["status"], "lost");
  EXPECT_FALSE(report["tracking_losses"].empty());
  EXPECT_FALSE(report["unplaced"].empty());
  // The trajectory holds the frames before the gap only.
  const Trajectory t = io::read_tum_trajectory(dir / "out" / "trajectory.txt");
  EXPECT_EQ(t.size(), kGap);
  EXPECT_EQ(report["frames"]["in_trajectory"], t.size());
  EXPECT_GT(report["frames"]["tracked"].get<std::size_t>(), t.size());
}

// A slower test (minutes on 2 cores): the whole pipeline on real frames.
TEST(HifiCli, IclNuimLivingRoomAgainstOpen3d) {
  OBJSCAN_REQUIRE_SHARED(scan, "icl-nuim-livingroom1-clean");
  const fs::path dir = objscan::testing::make_temp_dir("hifi_icl");
  const auto t0 = std::chrono::steady_clock::now();
  const objscan::testing::CliRun r = run_objscan("reconstruct " + scan.string() + " --pipeline hifi -o " + dir.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.out;
  std::cout << r.out << "wall " << seconds << " s\n";
  const Trajectory est = io::read_log_trajectory(dir / "trajectory.log");
  const Trajectory ref = io::read_log_trajectory(scan / "test_scene" / "trajectory.log");
  EXPECT_EQ(est.size(), 211u);
  eval::TrajectoryEvalOptions eo;
  eo.association.method = eval::Association::kIndex;
  const double rmse = eval::evaluate_trajectory(ref, est, eo).ate_m.rmse;
  std::cout << "ATE rmse against Open3D's trajectory: " << 1e3 * rmse << " mm\n";
  RecordProperty("rmse_vs_open3d_mm", std::to_string(1e3 * rmse));
  RecordProperty("seconds", std::to_string(seconds));
  EXPECT_LT(rmse, 0.03);  // measured 12.3 mm (objscan 2026-12-13)
  EXPECT_GT(io::read_ply_info(dir / "mesh.ply").face_count, 100000u);
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["fragments"].size(), 3u);
}

}  // namespace
}  // namespace objscan::hifi
