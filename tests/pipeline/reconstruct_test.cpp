// reconstruct(): outputs, report, honest loss, determinism across I/O modes.
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/reconstruct.h"
#include "pipeline/synth_source.h"
#include "testing/testing.h"

namespace objscan::pipeline {
namespace {

namespace fs = std::filesystem;

// The 640x480 configuration one octave down (as tests/tracking).
ReconstructOptions half_resolution() {
  ReconstructOptions o;
  odometry::OdometryOptions& od = o.tracker.odometry;
  od.num_levels = 3;
  od.iterations = {6, 8, 10};
  od.icp_finest_level = od.rgbd_finest_level = 0;
  o.tracker.model_scale = 1.0;
  o.tracker.tsdf.voxel_size_m = 0.01;
  o.version = "test";
  return o;
}

synth::PathOptions short_orbit() {
  synth::PathOptions p;
  p.frames = 30;
  p.speed = 0.1;
  return p;
}

TEST(Reconstruct, WritesMeshTrajectoriesAndReport) {
  const fs::path dir = objscan::testing::make_temp_dir("reconstruct");
  write_file_atomic(dir / "mesh.partial.ply", "stale");
  testing::SynthSource src("tabletop", "orbit", short_orbit());
  std::size_t callbacks = 0;
  const ReconstructResult r =
      reconstruct(src, half_resolution(), dir, [&](const tracking::FrameReport&, std::size_t) { ++callbacks; });
  ASSERT_TRUE(r.success) << r.report.dump(2);
  EXPECT_EQ(callbacks, 30u);
  EXPECT_EQ(r.frames_tracked, 30u);
  const io::PlyInfo ply = io::read_ply_info(dir / "mesh.ply");
  EXPECT_GT(ply.face_count, 1000u);
  EXPECT_TRUE(ply.has_colors);
  EXPECT_EQ(ply.encoding, io::PlyEncoding::kBinaryLittleEndian);
  EXPECT_FALSE(fs::exists(dir / "mesh.partial.ply"));
  const Trajectory tum = io::read_tum_trajectory(dir / "trajectory.txt");
  const Trajectory log = io::read_log_trajectory(dir / "trajectory.log");
  ASSERT_EQ(tum.size(), 30u);
  ASSERT_EQ(log.size(), 30u);
  EXPECT_NEAR(tum[5].timestamp_s, src.ground_truth()[5].timestamp_s, 1e-6);
  EXPECT_TRUE(tum[29].world_from_camera.isApprox(r.trajectory[29].world_from_camera, 1e-6));
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["status"], "success");
  EXPECT_TRUE(report["lost_at"].is_null());
  EXPECT_EQ(report["frames"]["tracked"], 30);
  EXPECT_EQ(report["version"], "test");
  EXPECT_EQ(report["options"]["odometry"]["method"], "hybrid");
  EXPECT_EQ(report["mesh"]["triangles"].get<std::size_t>(), ply.face_count);
  EXPECT_GT(report["median_ms"]["odometry"].get<double>(), 0.0);
  EXPECT_GT(report["frames_per_second"].get<double>(), 0.0);
  EXPECT_EQ(report["input"]["format"], "synth");
}

TEST(Reconstruct, ALostScanClaimsNoMesh) {
  const fs::path dir = objscan::testing::make_temp_dir("reconstruct");
  write_file_atomic(dir / "mesh.ply", "stale mesh of an earlier run");
  synth::PathOptions p;
  p.frames = 150;
  testing::SynthSource src("tabletop", "fast", p);
  const ReconstructResult r = reconstruct(src, half_resolution(), dir);
  ASSERT_FALSE(r.success);
  ASSERT_TRUE(r.loss);
  EXPECT_FALSE(fs::exists(dir / "mesh.ply"));
  EXPECT_TRUE(fs::exists(dir / "mesh.partial.ply"));
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["status"], "lost");
  EXPECT_EQ(report["lost_at"], r.loss->frame_index);
  EXPECT_EQ(report["reason"], tracking::to_string(r.loss->reason));
  EXPECT_LT(report["frames"]["tracked"].get<std::size_t>(), 150u);
  EXPECT_EQ(io::read_tum_trajectory(dir / "trajectory.txt").size(), r.frames_tracked);
}

// A covered lens for a fifth of a second (6 frames) while the camera moves
// on: the frames are skipped, not fused, tracking resumes, and report.json
// says which frames and why; the scan is a success.
TEST(Reconstruct, AGapIsSkippedReportedAndTheScanSucceeds) {
  const fs::path dir = objscan::testing::make_temp_dir("reconstruct_gap");
  synth::PathOptions p;
  p.frames = 40;
  p.speed = 40.0 / 600.0;
  testing::SynthSource synth("tabletop", "orbit", p);
  testing::BlankedSource src(synth, 15, 21);
  const ReconstructResult r = reconstruct(src, half_resolution(), dir);
  ASSERT_EQ(r.status, Status::kSuccess) << r.report.dump(2);
  EXPECT_TRUE(fs::exists(dir / "mesh.ply"));
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["status"], "success");
  ASSERT_EQ(report["gaps"].size(), 1u);
  const auto& g = report["gaps"][0];
  const std::int64_t first = synth.ground_truth()[15].index, last = synth.ground_truth()[20].index;
  EXPECT_EQ(g["first"], first);
  EXPECT_EQ(g["last"], last);
  EXPECT_EQ(g["frames"], 6);
  EXPECT_EQ(g["reason"], tracking::to_string(tracking::LossReason::kNoDepth));
  EXPECT_EQ(g["resumed"], true);
  EXPECT_EQ(report["frames"]["tracked"], 34);
  for (const StampedPose& s : io::read_tum_trajectory(dir / "trajectory.txt"))
    EXPECT_TRUE(s.index < first || s.index > last) << s.index;
}

// The lens covered for the last 6 frames: the scan ends while recovering.
// Partial: the mesh of what was tracked is whole (mesh.ply), the last
// frames are a gap tracking did not resume after.
TEST(Reconstruct, AScanThatEndsWhileRecoveringIsPartial) {
  const fs::path dir = objscan::testing::make_temp_dir("reconstruct_partial");
  write_file_atomic(dir / "mesh.partial.ply", "stale mesh of an earlier run");
  synth::PathOptions p;
  p.frames = 30;
  p.speed = 30.0 / 600.0;
  testing::SynthSource synth("tabletop", "orbit", p);
  testing::BlankedSource src(synth, 24, 30);
  const ReconstructResult r = reconstruct(src, half_resolution(), dir);
  ASSERT_EQ(r.status, Status::kPartial);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.loss);
  EXPECT_TRUE(fs::exists(dir / "mesh.ply"));
  EXPECT_FALSE(fs::exists(dir / "mesh.partial.ply"));
  const auto report = nlohmann::json::parse(read_file(dir / "report.json"));
  EXPECT_EQ(report["status"], "partial");
  ASSERT_EQ(report["gaps"].size(), 1u);
  EXPECT_EQ(report["gaps"][0]["resumed"], false);
  EXPECT_EQ(report["gaps"][0]["frames"], 6);
  EXPECT_EQ(report["frames"]["tracked"], 24);
}

TEST(Reconstruct, AnchoredToGroundTruthTheTrajectoryIsInTheScenesFrame) {
  ReconstructOptions o = half_resolution();
  o.write_mesh = false;
  o.anchor_to_ground_truth = true;
  synth::PathOptions p = short_orbit();
  p.frames = 8;
  p.speed = 0.1 * 8.0 / 30.0;  // the short orbit's speed per frame
  testing::SynthSource src("tabletop", "orbit", p);
  const ReconstructResult r = reconstruct(src, o, objscan::testing::make_temp_dir("reconstruct"));
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.trajectory[0].world_from_camera.isApprox(src.ground_truth()[0].world_from_camera, 1e-9));
  // Tracking then follows the ground truth within millimetres.
  EXPECT_LT(translation_distance(r.trajectory[7].world_from_camera, src.ground_truth()[7].world_from_camera), 0.005);
  EXPECT_EQ(r.report["options"]["anchor_to_ground_truth"], true);
}

TEST(Reconstruct, PrefetchedAndInlineReadingGiveTheSameTrajectoryBitForBit) {
  ReconstructOptions o = half_resolution();
  o.write_mesh = false;
  o.threads = 2;
  synth::PathOptions p = short_orbit();
  p.frames = 15;
  testing::SynthSource a("tabletop", "orbit", p), b("tabletop", "orbit", p);
  const ReconstructResult ra = reconstruct(a, o, objscan::testing::make_temp_dir("reconstruct_a"));
  o.prefetch = false;
  const ReconstructResult rb = reconstruct(b, o, objscan::testing::make_temp_dir("reconstruct_b"));
  ASSERT_EQ(ra.trajectory.size(), rb.trajectory.size());
  for (std::size_t i = 0; i < ra.trajectory.size(); ++i)
    EXPECT_TRUE(ra.trajectory[i].world_from_camera.matrix() == rb.trajectory[i].world_from_camera.matrix()) << i;
}

}  // namespace
}  // namespace objscan::pipeline
