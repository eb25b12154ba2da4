// Frame identity end to end: `objscan reconstruct` (with --stride / --first)
// writes the scan's own frame numbers, and capture times where it has them,
// into trajectory.txt and trajectory.log, so that `objscan eval traj --gt SCAN`
// pairs every estimated pose with its own frame, whatever the layout. The
// scans are one synthetic scan (`objscan synth`, a Redwood zip with capture
// times) and copies of its frames in the 7-Scenes, TUM and Open3D layouts,
// numbered from 500 / by time / from 100. (Skipped when the binary has not
// been built.)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/depth.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/trajectory_io.h"
#include "testing/testing.h"

namespace objscan::pipeline {
namespace {

namespace fs = std::filesystem;
using objscan::testing::CliRun;

constexpr int kFrames = 30;

CliRun objscan(const std::string& args) { return objscan::testing::run_objscan(args); }

// Each frame of the synthetic scan, handed to a layout writer.
template <typename Write>
void for_each_frame(const fs::path& scan, Write write) {
  const auto src = io::open_frame_source(scan);
  RgbdFrame f;
  for (int k = 0; src->next(f) == io::FrameStatus::kOk; ++k) write(k, f, src->camera());
}

std::string matrix_text(const Pose& p) {
  const Eigen::Matrix4d M = p.matrix();
  std::string s;
  for (int r = 0; r < 4; ++r) s += fmt::format("{} {} {} {}\n", M(r, 0), M(r, 1), M(r, 2), M(r, 3));
  return s;
}

std::string k_text(const PinholeCamera& c) {
  return fmt::format("{} 0 {}\n0 {} {}\n0 0 1\n", c.fx, c.cx, c.fy, c.cy);
}

// 7-Scenes / 3DMatch: frame-000500.* onwards, no capture times.
fs::path write_seven_scenes(const fs::path& scan, const fs::path& dir) {
  fs::create_directories(dir);
  ImageU16 raw;
  for_each_frame(scan, [&](int k, const RgbdFrame& f, const PinholeCamera& cam) {
    const std::string base = (dir / fmt::format("frame-{:06d}", 500 + k)).string();
    io::depth_m_to_raw(f.depth_m, 1000.0, raw);
    io::write_png_u16(base + ".depth.png", raw);
    io::write_png_rgb(base + ".color.png", f.color);
    write_file_atomic(base + ".pose.txt", matrix_text(*f.world_from_camera_gt));
    if (k == 0) write_file_atomic(dir / "camera-intrinsics.txt", k_text(cam));
  });
  return dir;
}

// TUM RGB-D: frames known by their times (numbered by position), depth / 5000,
// groundtruth.txt at the frames' times, intrinsics in a file of their own.
fs::path write_tum(const fs::path& scan, const fs::path& dir) {
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  std::ofstream rgb(dir / "rgb.txt"), depth(dir / "depth.txt"), gt(dir / "groundtruth.txt");
  ImageU16 raw;
  for_each_frame(scan, [&](int k, const RgbdFrame& f, const PinholeCamera& cam) {
    const double t = 1305031102.0 + f.timestamp_s;
    const std::string name = fmt::format("{:.6f}.png", t);
    io::depth_m_to_raw(f.depth_m, 5000.0, raw);
    io::write_png_u16(dir / "depth" / name, raw);
    io::write_png_rgb(dir / "rgb" / name, f.color);
    rgb << fmt::format("{:.6f} rgb/{}\n", t, name);
    depth << fmt::format("{:.6f} depth/{}\n", t + 0.004, name);  // depth a little after colour, as Kinect's
    const Eigen::Vector3d p = f.world_from_camera_gt->translation();
    const Eigen::Quaterniond q(f.world_from_camera_gt->rotation());
    gt << fmt::format("{:.6f} {} {} {} {} {} {} {}\n", t, p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
    if (k == 0) write_file_atomic(dir.parent_path() / "tum_intrinsics.txt", k_text(cam));
  });
  return dir;
}

// Open3D / ICL-NUIM: image/00100.png onwards, trajectory.log ids = file numbers.
fs::path write_open3d(const fs::path& scan, const fs::path& dir) {
  fs::create_directories(dir / "image");
  fs::create_directories(dir / "depth");
  Trajectory gt;
  ImageU16 raw;
  for_each_frame(scan, [&](int k, const RgbdFrame& f, const PinholeCamera& cam) {
    const std::string name = fmt::format("{:05d}.png", 100 + k);
    io::depth_m_to_raw(f.depth_m, 1000.0, raw);
    io::write_png_u16(dir / "depth" / name, raw);
    io::write_png_rgb(dir / "image" / name, f.color);
    gt.push_back({static_cast<double>(100 + k), 100 + k, *f.world_from_camera_gt});
    if (k == 0) io::write_open3d_intrinsics(dir / "camera_intrinsic.json", cam);
  });
  io::write_log_trajectory(dir / "trajectory.log", gt);
  return dir;
}

class CliFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(objscan::testing::objscan_binary())) GTEST_SKIP() << "objscan is not built";
    dir_ = objscan::testing::make_temp_dir("cli_frames");  // one per test: ctest runs them in parallel
    const CliRun synth = objscan(fmt::format("synth --frames {} --speed 0.1 --width 320 --height 240 --noise carmine -o {}",
                                             kFrames, (dir_ / "scan.zip").string()));
    ASSERT_EQ(synth.code, 0) << synth.out;
  }

  // `reconstruct scan args`: its outputs' folder; the run must succeed.
  fs::path reconstruct(const fs::path& scan, const std::string& name, const std::string& args) const {
    const fs::path out = dir_ / name;
    const CliRun r = objscan("reconstruct " + scan.string() + " --voxel 0.01 --no-mesh " + args + " -o " + out.string());
    EXPECT_EQ(r.code, 0) << r.out;
    return out;
  }

  // `eval traj --json`, parsed; the run must succeed.
  static nlohmann::json eval(const fs::path& gt, const fs::path& est) {
    const CliRun r = objscan("eval traj --gt " + gt.string() + " --est " + est.string() + " --json");
    EXPECT_EQ(r.code, 0) << r.out;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  }

  // Both trajectories against the scan: every pose matched, to its own frame
  // (first..last by number), with a small error.
  static void expect_frames_match(const fs::path& gt, const fs::path& out, std::size_t frames, std::int64_t first,
                                  std::int64_t last, const std::string& txt_association) {
    for (const char* name : {"trajectory.txt", "trajectory.log"}) {
      SCOPED_TRACE(name);
      const nlohmann::json e = eval(gt, out / name);
      if (e.empty()) return;
      EXPECT_EQ(e["est_poses"], frames);
      EXPECT_EQ(e["matched"], frames);
      EXPECT_EQ(e["association"]["method"], std::string(name) == "trajectory.log" ? "index" : txt_association);
      EXPECT_EQ(e["matched_frames"]["gt"], nlohmann::json::array({first, last}));
      EXPECT_EQ(e["matched_frames"]["est"], nlohmann::json::array({first, last}));
      EXPECT_EQ(e["matched_frames"]["same_index"], frames);  // each pose paired with its own frame
      EXPECT_LT(e["ate_m"]["rmse"].get<double>(), 0.01);
    }
  }

  fs::path dir_;
};

// Redwood zip: frames 1..30 with capture times; every 2nd from frame 4.
TEST_F(CliFrames, RedwoodZipSubsampledKeepsNumbersAndTimes) {
  const fs::path scan = dir_ / "scan.zip";
  const fs::path out = reconstruct(scan, "redwood", "--stride 2 --first 4");
  const auto report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["input"]["frames"], nlohmann::json({{"stride", 2}, {"first", 4}, {"last", nullptr}}));
  EXPECT_EQ(report["frames"]["read"], 14);
  const Trajectory t = io::read_tum_trajectory(out / "trajectory.txt");
  ASSERT_EQ(t.size(), 14u);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].index, 4 + 2 * static_cast<std::int64_t>(i));
    EXPECT_NEAR(t[i].timestamp_s, (t[i].index - 1) / 30.0, 1e-6);  // the frame's capture time, not its number
  }
  expect_frames_match(scan, out, 14, 4, 30, "timestamp");
  // The sidecar ground truth (.log, frame numbers) pairs by number with both.
  expect_frames_match(dir_ / "scan.gt.log", out, 14, 4, 30, "index");
}

// 7-Scenes frames numbered from 500: before, trajectory.txt said 0..N-1 and
// eval found "no poses in common by frame index".
TEST_F(CliFrames, SevenScenesFromFrame500) {
  const fs::path scan = write_seven_scenes(dir_ / "scan.zip", dir_ / "seven");
  const fs::path out = reconstruct(scan, "seven_out", "--first 503 --last 527 --stride 3");
  const Trajectory t = io::read_tum_trajectory(out / "trajectory.txt");
  ASSERT_EQ(t.size(), 9u);  // 503, 506, ..., 527
  EXPECT_EQ(t.front().index, 503);
  EXPECT_EQ(t.front().timestamp_s, 503.0);  // no capture times: the timestamp is the frame number
  const auto report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["input"]["frames"], nlohmann::json({{"stride", 3}, {"first", 503}, {"last", 527}}));
  expect_frames_match(scan, out, 9, 503, 527, "index");
  // integrate finds each frame's pose in that trajectory by number (the scan has no times).
  const CliRun fuse = objscan("integrate " + scan.string() + " --poses " + (out / "trajectory.txt").string() +
                              " --voxel 0.01 -o " + (dir_ / "seven.ply").string());
  ASSERT_EQ(fuse.code, 0) << fuse.out;
  const auto fused = nlohmann::json::parse(read_file(dir_ / "seven.report.json"));
  EXPECT_EQ(fused["pose_matching"], "frame index");
  EXPECT_EQ(fused["frames"]["integrated"], 9);
  EXPECT_EQ(fused["frames"]["skipped_no_pose"], kFrames - 9);
  // And the whole scan: frames 500..529.
  const fs::path all = reconstruct(scan, "seven_all", "");
  expect_frames_match(scan, all, kFrames, 500, 500 + kFrames - 1, "index");
}

// TUM: frames are numbered by position; the .log estimate (numbers only)
// pairs with the sequence's ground truth as well as the TUM one (times).
TEST_F(CliFrames, TumSequenceByTimeAndByNumber) {
  const fs::path scan = write_tum(dir_ / "scan.zip", dir_ / "tum" / "seq");
  const fs::path out =
      reconstruct(scan, "tum_out", "--first 5 --stride 2 --intrinsics " + (dir_ / "tum" / "tum_intrinsics.txt").string());
  expect_frames_match(scan, out, 13, 5, 29, "timestamp");
}

// Open3D layout from file 00100: .log ground truth by file number.
TEST_F(CliFrames, Open3dFromFrame100) {
  const fs::path scan = write_open3d(dir_ / "scan.zip", dir_ / "open3d");
  const fs::path out = reconstruct(scan, "open3d_out", "--stride 2");
  expect_frames_match(scan, out, 15, 100, 128, "index");
}

TEST_F(CliFrames, BadSelectionsAreOneLineNamingTheScan) {
  const fs::path scan = dir_ / "scan.zip";
  for (const char* args : {"--stride 0", "--first 9 --last 3", "--first 900"}) {
    SCOPED_TRACE(args);
    const CliRun r = objscan("reconstruct " + scan.string() + " " + args + " -o " + (dir_ / "bad").string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find(scan.string()), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
}

}  // namespace
}  // namespace objscan::pipeline
