// The hifi pipeline on a synthetic closed orbit with biased odometry: loop
// closure must undo most of the drift that the fast pipeline keeps; a run
// resumes from its outputs and gives the same trajectory bit for bit.
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/ply.h"
#include "hifi/hifi_testing.h"
#include "testing/testing.h"

namespace objscan::hifi {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pipeline::testing::SynthSource;

constexpr std::size_t kFrames = 117;  // four fragments of 30 sharing their border frames

double ate_rmse(const Trajectory& gt, const Trajectory& est) { return eval::evaluate_trajectory(gt, est).ate_m.rmse; }

tracking::TrackerOptions drifting_tracker() {
  tracking::TrackerOptions t = testing::half_resolution_tracker();
  t.injected_drift = testing::drift();
  return t;
}

// One hifi run shared by the tests of the suite (it takes the most time).
class HifiSynth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test in a process of its own, in parallel: one folder per process.
    dir_ = new fs::path(fs::temp_directory_path() / "objscan-tests" /
                        ("hifi_synth_first_run_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    SynthSource src("tabletop", "orbit", testing::closed_orbit(kFrames));
    result_ = new HifiResult(reconstruct(src, testing::small_hifi(drifting_tracker()), *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete result_;
    delete dir_;
  }
  // A copy of the first run's outputs to resume from.
  static fs::path copy_of_first_run(const std::string& name) {
    const fs::path d = objscan::testing::make_temp_dir(name);
    fs::copy(*dir_, d, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    return d;
  }
  static fs::path* dir_;
  static HifiResult* result_;
};
fs::path* HifiSynth::dir_ = nullptr;
HifiResult* HifiSynth::result_ = nullptr;

TEST_F(HifiSynth, LoopClosureHalvesTheDriftOfTheFastPipeline) {
  SynthSource fast_src("tabletop", "orbit", testing::closed_orbit(kFrames));
  pipeline::ReconstructOptions fo;
  fo.tracker = drifting_tracker();
  fo.write_mesh = false;
  const pipeline::ReconstructResult fast = pipeline::reconstruct(fast_src, fo, objscan::testing::make_temp_dir("fast"));
  ASSERT_TRUE(fast.success) << fast.report.dump(2);
  const double fast_ate = ate_rmse(fast_src.ground_truth(), fast.trajectory);
  const double hifi_ate = ate_rmse(fast_src.ground_truth(), result_->trajectory);
  std::cout << "ATE rmse: fast " << 1e3 * fast_ate << " mm, hifi " << 1e3 * hifi_ate << " mm\n";
  RecordProperty("fast_ate_mm", std::to_string(1e3 * fast_ate));
  RecordProperty("hifi_ate_mm", std::to_string(1e3 * hifi_ate));
  EXPECT_EQ(result_->trajectory.size(), kFrames);
  EXPECT_GT(fast_ate, 0.01) << "the injected drift should be measurable";
  EXPECT_LE(hifi_ate, 0.5 * fast_ate);
  EXPECT_GE(result_->fragments.size(), 4u);
  EXPECT_GT(result_->loop_closures_found, 0u);
}

TEST_F(HifiSynth, WritesEveryStagesOutputsAndTheReport) {
  const fs::path& dir = *dir_;
  for (const char* f : {"mesh.ply", "trajectory.txt", "trajectory.log", "report.json", "fragments/fragment_000.ply",
                        "fragments/fragment_000.json", "scene/global_registration.json",
                        "scene/global_registration_optimized.json", "scene/refined_registration_optimized.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const io::PlyInfo ply = io::read_ply_info(dir / "mesh.ply");
  EXPECT_GT(ply.face_count, 1000u);
  EXPECT_TRUE(ply.has_colors);
  EXPECT_TRUE(io::read_ply_info(dir / "fragments/fragment_001.ply").has_normals);
  const json report = json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["pipeline"], "hifi");
  EXPECT_EQ(report["status"], "success");
  EXPECT_EQ(report["version"], "test");
  EXPECT_EQ(report["fragments"].size(), result_->fragments.size());
  EXPECT_EQ(report["frames"]["tracked"], kFrames);
  EXPECT_TRUE(report["reused"]["fragments"].empty());
  EXPECT_FALSE(report["reused"]["registration"].get<bool>());
  EXPECT_GT(report["seconds"]["registration"].get<double>(), 0.0);
  EXPECT_EQ(report["loop_closures"]["in_fragments"]["found"], result_->loop_closures_found);
  EXPECT_TRUE(report["loop_closures"]["between_fragments"]["registration"].contains("pairs"));
  // Shared border frames: fragment s+1 starts at fragment s's last frame.
  for (std::size_t s = 0; s + 1 < result_->fragments.size(); ++s) {
    EXPECT_FALSE(result_->fragments[s].lost);
    EXPECT_EQ(result_->fragments[s].frames.back().index, result_->fragments[s + 1].frames.front().index);
  }
}

TEST_F(HifiSynth, ResumesWhereOutputsAreMissingWithTheSameTrajectory) {
  const fs::path dir = copy_of_first_run("resume");
  fs::remove(dir / "fragments/fragment_001.meta.json");
  fs::remove(dir / "scene/refinement.manifest.json");
  fs::remove(dir / "mesh.ply");
  SynthSource src("tabletop", "orbit", testing::closed_orbit(kFrames));
  HifiOptions o = testing::small_hifi(drifting_tracker());
  const HifiResult r = reconstruct(src, o, dir);
  EXPECT_EQ(read_file(dir / "trajectory.txt"), read_file(*dir_ / "trajectory.txt"));
  EXPECT_EQ(read_file(dir / "scene/refined_registration_optimized.json"),
            read_file(*dir_ / "scene/refined_registration_optimized.json"));
  std::vector<int> expected;
  for (int id = 0; id < static_cast<int>(result_->fragments.size()); ++id)
    if (id != 1) expected.push_back(id);
  EXPECT_EQ(r.reused.fragments, expected);
  EXPECT_TRUE(r.reused.registration);
  EXPECT_FALSE(r.reused.refinement);
  EXPECT_FALSE(r.reused.integration);
  const json report = json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["reused"]["fragments"].size(), expected.size());

  // A refinement option changes stages 4 and 5 only.
  o.scene.refine_iterations = {20, 10};
  const HifiResult changed = reconstruct(src, o, dir);
  EXPECT_EQ(changed.reused.fragments.size(), result_->fragments.size());
  EXPECT_TRUE(changed.reused.registration);
  EXPECT_FALSE(changed.reused.refinement);
  EXPECT_FALSE(changed.reused.integration);
  // Nothing changed: every stage reused.
  const HifiResult again = reconstruct(src, o, dir);
  EXPECT_TRUE(again.reused.refinement && again.reused.integration);
  EXPECT_EQ(again.trajectory.size(), kFrames);
}

TEST_F(HifiSynth, AStageOneOptionRedoesEverythingAndRunsAreDeterministic) {
  const fs::path dir = copy_of_first_run("tracker_option");
  SynthSource src("tabletop", "orbit", testing::closed_orbit(kFrames));
  HifiOptions o = testing::small_hifi(drifting_tracker());
  o.max_frames = 45;  // changes what stage 1 reads: nothing may be reused
  const HifiResult r = reconstruct(src, o, dir);
  EXPECT_TRUE(r.reused.fragments.empty());
  EXPECT_FALSE(r.reused.registration || r.reused.refinement || r.reused.integration);
  EXPECT_EQ(r.trajectory.size(), 45u);
  EXPECT_EQ(r.fragments.size(), 2u);
  EXPECT_FALSE(fs::exists(dir / "fragments/fragment_002.meta.json")) << "stale fragments are removed";

  // Determinism: the same input, options and threads from scratch give the same trajectory.
  o.resume = false;
  o.write_mesh = false;
  const fs::path fresh = objscan::testing::make_temp_dir("determinism");
  SynthSource again("tabletop", "orbit", testing::closed_orbit(kFrames));
  reconstruct(again, o, fresh);
  EXPECT_EQ(read_file(fresh / "trajectory.txt"), read_file(dir / "trajectory.txt"));
  EXPECT_EQ(read_file(fresh / "scene/refined_registration_optimized.json"),
            read_file(dir / "scene/refined_registration_optimized.json"));
}

}  // namespace
}  // namespace objscan::hifi
