// Whole inspections of a small synthetic reconstruction, good and with
// faults injected into the trajectory its frames are fused at. These cases
// (seed 7) are not among the calibration's (calibrate_main.cpp: seeds 1-4).
#include "inspect_cases.h"

#include <fstream>

#include <gtest/gtest.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/inspect/inspect.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/tracking/tracker.h"
#include "testing/testing.h"

namespace objscan::inspect {
namespace {

namespace fs = std::filesystem;
using testing::Fault;
using testing::FaultSpec;

class InspectCases : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(objscan::testing::make_temp_dir("inspect_cases"));
    testing::SynthScan s;
    s.frames = 120;
    s.seed = 7;
    testing::write_synth_scan(scan(), s);
    status_ = new std::string(testing::reconstruct_into(scan(), good()));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(*root_, ec);
    delete root_;
    delete status_;
  }
  static fs::path scan() { return *root_ / "scan.zip"; }
  static fs::path good() { return *root_ / "good"; }

  // The good reconstruction with a fault in its trajectory, fused again, inspected.
  static Inspection with_fault(const std::string& name, const FaultSpec& f) {
    const Trajectory t = io::read_trajectory(good() / "trajectory.log");
    const Trajectory bad = testing::inject(t, f, testing::looked_at(t), testing::world_up(t));
    const fs::path dir = *root_ / name;
    // Fused to 2 m only (the reconstruction: 3 m): the same object region, a fraction of the floor to mesh.
    tsdf::TsdfOptions tsdf = tracking::default_model_options();
    tsdf.depth_max_m = 2.0;
    testing::make_folder_with_trajectory(good(), scan(), bad, dir, tsdf);
    return inspect(dir, InspectOptions{});
  }

  static fs::path* root_;
  static std::string* status_;
};
fs::path* InspectCases::root_ = nullptr;
std::string* InspectCases::status_ = nullptr;

bool failed(const Inspection& r, const std::string& check) {
  for (const Check& c : r.verdict.checks)
    if (c.name == check) return !c.passed;
  return false;
}

TEST_F(InspectCases, GoodReconstructionIsAcceptedWithThumbnail) {
  ASSERT_EQ(*status_, "success");
  const Inspection r = inspect(good(), InspectOptions{});
  EXPECT_TRUE(r.verdict.accept) << summary_line(r);
  EXPECT_GE(r.verdict.score, 0.5);
  ASSERT_TRUE(r.consistency);
  EXPECT_GT(r.consistency->consistency.within, 0.9);
  EXPECT_LT(r.ghosting.share(), 0.02);
  EXPECT_EQ(r.topology.significant_components, 1u);
  EXPECT_TRUE(fs::exists(good() / kThumbnailFile));
  const auto j = nlohmann::json::parse(read_file(good() / kInspectionFile));
  EXPECT_EQ(j["verdict"], "accept");
  EXPECT_EQ(j["summary"], summary_line(r));
}

TEST_F(InspectCases, JumpIsRejectedAndLocated) {
  FaultSpec f;
  f.kind = Fault::kJump;
  f.at = 0.5;
  f.translation_m = 0.04;
  f.rotation_deg = 3.0;
  const Inspection r = with_fault("jump", f);
  EXPECT_FALSE(r.verdict.accept) << summary_line(r);
  EXPECT_LT(r.verdict.score, 0.5);
  ASSERT_TRUE(r.consistency);
  // The worst window lies on one side of the jump or straddles it: within a window of frame 61.
  const std::int64_t jump_frame = 61;  // frame numbers start at 1
  const auto& w = r.consistency->worst;
  EXPECT_LE(std::min(std::abs(w.first_index - jump_frame), std::abs(w.last_index - jump_frame)), 30) << w.first_index;
}

TEST_F(InspectCases, SlowDriftIsRejected) {
  FaultSpec f;
  f.kind = Fault::kDrift;
  f.at = 0.2;
  f.translation_m = 0.05;
  f.rotation_deg = 6.0;
  const Inspection r = with_fault("drift", f);
  EXPECT_FALSE(r.verdict.accept) << summary_line(r);
}

TEST_F(InspectCases, SwappedSegmentIsRejected) {
  FaultSpec f;
  f.kind = Fault::kSwap;
  f.at = 0.3;
  f.segment = 0.12;
  const Inspection r = with_fault("swap", f);
  EXPECT_FALSE(r.verdict.accept) << summary_line(r);
  EXPECT_TRUE(failed(r, "worst_window") || failed(r, "consistency")) << summary_line(r);
}

TEST_F(InspectCases, TinyPerturbationIsStillAccepted) {
  // A 3 mm, 0.3 degree jump is within what fusion absorbs: not a fault a person would see.
  FaultSpec f;
  f.kind = Fault::kJump;
  f.translation_m = 0.003;
  f.rotation_deg = 0.3;
  const Inspection r = with_fault("tiny", f);
  EXPECT_TRUE(r.verdict.accept) << summary_line(r);
}

TEST_F(InspectCases, LostTrackingIsRejectedWhateverTheMeasures) {
  const fs::path dir = *root_ / "lost";
  fs::create_directories(dir);
  for (const char* f : {"trajectory.log", "frames.csv"}) fs::copy_file(good() / f, dir / f);
  fs::copy_file(good() / "mesh.ply", dir / "mesh.partial.ply");
  auto report = nlohmann::json::parse(read_file(good() / "report.json"));
  report["status"] = "lost";
  report["lost_at"] = 80;
  report["reason"] = "too few inliers";
  write_file_atomic(dir / "report.json", report.dump());
  const Inspection r = inspect(dir, InspectOptions{});
  EXPECT_FALSE(r.verdict.accept);
  EXPECT_EQ(r.verdict.score, 0.0);
  ASSERT_FALSE(r.verdict.reasons.empty());
  EXPECT_EQ(r.verdict.reasons[0], "tracking was lost at frame 80 (too few inliers)");
  EXPECT_TRUE(r.folder.partial_mesh);
}

TEST_F(InspectCases, MissingScanIsAnErrorNamingIt) {
  const fs::path dir = *root_ / "moved";
  fs::create_directories(dir);
  for (const char* f : {"trajectory.log", "mesh.ply"}) fs::copy_file(good() / f, dir / f);
  auto report = nlohmann::json::parse(read_file(good() / "report.json"));
  report["input"]["path"] = (*root_ / "gone.zip").string();
  write_file_atomic(dir / "report.json", report.dump());
  try {
    inspect(dir, InspectOptions{});
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("gone.zip"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / kInspectionFile));
  // Without consistency it judges from the rest.
  InspectOptions o;
  o.measure_consistency = false;
  EXPECT_TRUE(inspect(dir, o).verdict.accept);
}

}  // namespace
}  // namespace objscan::inspect
