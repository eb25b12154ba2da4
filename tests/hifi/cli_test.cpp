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
#include "objscan/io/trajectory_io.h"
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
