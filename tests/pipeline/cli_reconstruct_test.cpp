// `objscan reconstruct` end to end on a small synthetic Redwood zip written
// by `objscan synth` (skipped when the binary has not been built).
#include <cstdio>
#include <filesystem>
#include <string>


#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/tracking/color_registration.h"
#include "testing/testing.h"

namespace objscan::pipeline {
namespace {

namespace fs = std::filesystem;

using objscan::testing::CliRun;

CliRun objscan(const std::string& args) { return objscan::testing::run_objscan(args); }

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += (c == '\n');
  return n;
}

class CliReconstruct : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(objscan::testing::objscan_binary())) GTEST_SKIP() << "objscan is not built";
    dir_ = objscan::testing::make_temp_dir("cli_reconstruct");
    const CliRun synth = objscan("synth --frames 30 --speed 0.1 --width 320 --height 240 --noise carmine -o " +
                                 (dir_ / "scan.zip").string());
    ASSERT_EQ(synth.code, 0) << synth.out;
  }
  fs::path dir_;
};

TEST_F(CliReconstruct, ReconstructsASyntheticScan) {
  const fs::path out = dir_ / "out";
  const CliRun r = objscan("reconstruct " + (dir_ / "scan.zip").string() + " --voxel 0.01 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("success"), std::string::npos) << r.out;
  const io::PlyInfo ply = io::read_ply_info(out / "mesh.ply");
  EXPECT_GT(ply.face_count, 500u);
  EXPECT_TRUE(ply.has_colors);
  EXPECT_EQ(io::read_tum_trajectory(out / "trajectory.txt").size(), 30u);
  EXPECT_EQ(io::read_log_trajectory(out / "trajectory.log").size(), 30u);
  const auto report = nlohmann::json::parse(read_file(out / "report.json"));
  EXPECT_EQ(report["status"], "success");
  EXPECT_EQ(report["input"]["format"], "redwood-zip");
  EXPECT_EQ(report["options"]["tsdf"]["voxel_size_m"], 0.01);
  // The estimate against the scan's ground truth, through objscan eval.
  const CliRun e = objscan("eval traj --gt " + (dir_ / "scan.gt.log").string() + " --est " +
                           (out / "trajectory.log").string() + " --json");
  ASSERT_EQ(e.code, 0) << e.out;
}

TEST_F(CliReconstruct, JsonPrintsTheReport) {
  const CliRun r = objscan("reconstruct " + (dir_ / "scan.zip").string() +
                           " --voxel 0.01 --max-frames 10 --no-mesh --json -o " + (dir_ / "j").string() + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["frames"]["read"], 10);
  EXPECT_FALSE(fs::exists(dir_ / "j" / "mesh.ply"));
  EXPECT_EQ(report["options"]["preprocess"]["color_registration"], "none");
}

TEST_F(CliReconstruct, ColorCameraRegistersColourAndIsReported) {
  const CliRun r = objscan("reconstruct " + (dir_ / "scan.zip").string() +
                           " --voxel 0.01 --max-frames 5 --no-mesh --json --color-camera 262,262,160,120,0,0,0 -o " +
                           (dir_ / "c").string() + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto reg = nlohmann::json::parse(r.out)["options"]["preprocess"]["color_registration"];
  EXPECT_EQ(reg["fx"], 262.0);
  EXPECT_EQ(reg["cy"], 120.0);
  const CliRun bad = objscan("reconstruct " + (dir_ / "scan.zip").string() + " --color-camera kinect9 -o " +
                             (dir_ / "x").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("kinect9"), std::string::npos) << bad.out;
}

// --color-camera auto (the default) registers the colour of raw Kinect v1
// scans (7-Scenes) with the nominal Kinect v1 colour camera.
TEST_F(CliReconstruct, AutoColorCameraRegistersRawKinectScans) {
  OBJSCAN_REQUIRE_SHARED(kitchen, "7scenes-redkitchen");
  const CliRun r = objscan("reconstruct " + kitchen.string() + " --max-frames 2 --no-mesh --json -o " +
                           (dir_ / "k").string() + " 2>/dev/null");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto reg = nlohmann::json::parse(r.out)["options"]["preprocess"]["color_registration"];
  ASSERT_TRUE(reg.is_object()) << reg;
  EXPECT_EQ(reg["fx"], tracking::ColorRegistration::kinect_v1().fx);
}

TEST_F(CliReconstruct, BadInputEndsWithOneLineNamingTheFile) {
  const std::string missing = (dir_ / "no-such-scan.zip").string();
  CliRun r = objscan("reconstruct " + missing + " -o " + (dir_ / "x").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.out), 1u) << r.out;
  EXPECT_NE(r.out.find(missing), std::string::npos) << r.out;
  r = objscan("reconstruct " + (dir_ / "scan.zip").string() + " --odometry sift -o " + (dir_ / "x").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("sift"), std::string::npos) << r.out;
  r = objscan("reconstruct " + (dir_ / "scan.zip").string() + " --voxel -1 -o " + (dir_ / "x").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("voxel_size_m"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace objscan::pipeline
