// Tracking lost between fragments: four blank frames in a synthetic orbit
// while the camera moves on. The border has no odometry: registration must
// place the fragment after it ("partial": the mesh is whole), or, when no
// registration is accepted, the fragments after it are unplaced ("lost": no
// trajectory row claims their poses, the mesh is mesh.partial.ply).
#include <filesystem>
#include <numbers>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/trajectory_io.h"
#include "hifi/hifi_testing.h"
#include "testing/testing.h"

namespace objscan::hifi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pipeline::testing::SynthSource;

constexpr std::size_t kFrames = 64;
constexpr std::size_t kBlankBegin = 24, kBlankEnd = 28;  // frames 24-27 without depth

// The per-frame motion of synth_test's orbit (one loop in 117 frames), 64 frames of it.
synth::PathOptions orbit_part() {
  synth::PathOptions p = testing::closed_orbit(kFrames);
  p.speed = static_cast<double>(kFrames) / 117.0;
  return p;
}

// Lost after three failed frames (the default waits ten).
HifiOptions quick_loss() {
  tracking::TrackerOptions t = testing::half_resolution_tracker();
  t.recovery_frames = 2;
  // An object scan: without the floor to the horizon, whose planes let a
  // wrong global registration pass the tests.
  t.tsdf.depth_max_m = t.preprocess.depth_max_m = t.odometry.depth_max_m = 1.8;
  return testing::small_hifi(t);
}

bool in_gap(std::int64_t index) {
  return index >= static_cast<std::int64_t>(kBlankBegin) && index < static_cast<std::int64_t>(kBlankEnd);
}

// The run with the tracking break (the expensive part, ~15 s on two loaded
// cores). ctest runs each TEST in its own process, so one TEST runs it once
// and calls the checks below on it.
struct LostRun {
  // One folder per process (ctest runs tests in parallel).
  fs::path dir = fs::temp_directory_path() / "objscan-tests" / ("hifi_lost_" + std::to_string(::getpid()));
  SynthSource synth{"tabletop", "orbit", orbit_part()};
  testing::BlankedSource source{synth, kBlankBegin, kBlankEnd};
  HifiResult result;
  LostRun() {
    fs::remove_all(dir);
    result = reconstruct(source, quick_loss(), dir);
  }
  ~LostRun() { fs::remove_all(dir); }
};

void check_a_lost_border_is_placed_by_registration(const LostRun& run) {
  const HifiResult& r = run.result;
  ASSERT_GE(r.fragments.size(), 2u);
  const Fragment& before = r.fragments[0];
  ASSERT_TRUE(before.lost);
  ASSERT_TRUE(before.loss);
  EXPECT_EQ(before.loss->frame_index, static_cast<std::int64_t>(kBlankBegin));
  EXPECT_EQ(before.loss->reason, tracking::LossReason::kNoDepth);
  EXPECT_EQ(r.fragments[1].frames.front().index, static_cast<std::int64_t>(kBlankEnd));
  EXPECT_EQ(r.lost_borders, 1u);
  EXPECT_EQ(r.status, HifiStatus::kPartial);
  EXPECT_EQ(r.placed, std::vector<bool>(r.fragments.size(), true));
  // The premise: the camera jumped during the gap (the chained guess is that far off).
  const Trajectory& gt = run.synth.ground_truth();
  ASSERT_GT(translation_distance(gt[kBlankBegin - 1].world_from_camera, gt[kBlankEnd].world_from_camera), 0.05);
  // Every tracked frame in the trajectory, none of the gap, all near the truth.
  EXPECT_EQ(r.trajectory.size(), kFrames - (kBlankEnd - kBlankBegin));
  EXPECT_EQ(r.frames_tracked, r.trajectory.size());
  for (const StampedPose& p : r.trajectory) EXPECT_FALSE(in_gap(p.index)) << p.index;
  // Fragment 1 placed by the global registration across the border (measured ~0.1 deg, 4 mm).
  const Pose truth = gt[0].world_from_camera.inverse() * gt[kBlankEnd].world_from_camera;
  EXPECT_LT(rotation_distance(truth, r.world_from_fragment[1]), 1.0 * std::numbers::pi / 180.0);
  EXPECT_LT(translation_distance(truth, r.world_from_fragment[1]), 0.015);
  const eval::TrajectoryEvaluation ev = eval::evaluate_trajectory(gt, r.trajectory);
  EXPECT_LT(ev.ate_m.max, 0.03);
  EXPECT_LT(ev.ate_m.rmse, 0.015);

  const json report = json::parse(read_file(run.dir / "report.json"));
  EXPECT_EQ(report["status"], "partial");
  ASSERT_EQ(report["tracking_losses"].size(), 1u);
  EXPECT_EQ(report["tracking_losses"][0]["fragment"], 0);
  EXPECT_EQ(report["tracking_losses"][0]["frame"], kBlankBegin);
  EXPECT_TRUE(report["unplaced"].empty());
  EXPECT_EQ(report["frames"]["tracked"], r.trajectory.size());
  EXPECT_EQ(report["fragments"][1]["placed"], true);
  // The pair across the border was registered globally and kept, never trusted.
  bool across = false;
  for (const json& p : report["loop_closures"]["between_fragments"]["registration"]["pairs"]) {
    if (p["source"] != 0 || p["target"] != 1) continue;
    across = true;
    EXPECT_EQ(p["across_lost_border"], true);
    EXPECT_EQ(p["adjacent"], false);
  }
  EXPECT_TRUE(across);
  EXPECT_TRUE(fs::exists(run.dir / "mesh.ply"));
  EXPECT_FALSE(fs::exists(run.dir / "mesh.partial.ply"));
}

// Registration that accepts nothing: fragments 1.. cannot be placed. On the
// first run's outputs: stage 1 is reused, the scene stages are not.
void check_unplaced_fragments_are_left_out_and_reported(const LostRun& run) {
  const fs::path dir = objscan::testing::make_temp_dir("hifi_lost_unplaced");
  fs::copy(run.dir, dir, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  HifiOptions o = quick_loss();
  o.scene.min_information_ratio = 1e6;
  SynthSource synth("tabletop", "orbit", orbit_part());  // a fresh source: reconstruct reads from its start
  testing::BlankedSource src(synth, kBlankBegin, kBlankEnd);
  const HifiResult r = reconstruct(src, o, dir);
  EXPECT_EQ(r.reused.fragments.size(), r.fragments.size());
  EXPECT_FALSE(r.reused.registration || r.reused.integration);
  EXPECT_EQ(r.status, HifiStatus::kLost);
  ASSERT_GE(r.fragments.size(), 2u);
  std::vector<bool> expected(r.fragments.size(), false);
  expected[0] = true;
  EXPECT_EQ(r.placed, expected);
  // Only fragment 0's frames have poses, in the result and in both files.
  EXPECT_EQ(r.trajectory.size(), r.fragments[0].frames.size());
  EXPECT_EQ(r.trajectory.back().index, static_cast<std::int64_t>(kBlankBegin) - 1);
  EXPECT_EQ(io::read_tum_trajectory(dir / "trajectory.txt").size(), r.trajectory.size());
  EXPECT_EQ(io::read_log_trajectory(dir / "trajectory.log").size(), r.trajectory.size());
  EXPECT_FALSE(fs::exists(dir / "mesh.ply")) << "the first run's whole mesh must not stay";
  EXPECT_TRUE(fs::exists(dir / "mesh.partial.ply"));
  const json report = json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["status"], "lost");
  EXPECT_EQ(report["mesh"]["path"], "mesh.partial.ply");
  EXPECT_EQ(report["mesh"]["partial"], true);
  EXPECT_EQ(report["frames"]["in_trajectory"], r.trajectory.size());
  EXPECT_EQ(report["frames"]["tracked"], run.result.frames_tracked);
  ASSERT_EQ(report["unplaced"].size(), r.fragments.size() - 1);
  EXPECT_EQ(report["unplaced"][0]["fragment"], 1);
  EXPECT_EQ(report["unplaced"][0]["first_frame"], kBlankEnd);
  EXPECT_EQ(report["fragments"][1]["placed"], false);
}

TEST(HifiLost, PartialWhenRegistrationPlacesTheFragmentsElseLost) {
  const LostRun run;
  {
    SCOPED_TRACE("partial");
    check_a_lost_border_is_placed_by_registration(run);
  }
  {
    SCOPED_TRACE("lost");
    check_unplaced_fragments_are_left_out_and_reported(run);
  }
}

}  // namespace
}  // namespace objscan::hifi
