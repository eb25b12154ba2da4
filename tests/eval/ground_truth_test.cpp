#include "objscan/eval/ground_truth.h"

#include <fstream>

#include "objscan/core/error.h"
#include "objscan/io/redwood_writer.h"
#include "objscan/io/trajectory_io.h"
#include "testing/testing.h"

namespace objscan::eval {
namespace {

namespace fs = std::filesystem;

void write_pose(const fs::path& path, double tx) {
  std::ofstream(path) << "1 0 0 " << tx << "\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
}

TEST(GroundTruth, ReadsPoseFoldersInFrameOrder) {
  const fs::path dir = ::objscan::testing::make_temp_dir("gt");
  write_pose(dir / "frame-000010.pose.txt", 10);
  write_pose(dir / "frame-000002.pose.txt", 2);
  std::ofstream(dir / "frame-000002.color.png") << "not a pose";
  const Trajectory t = read_trajectory_or_scan(dir);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].index, 2);
  EXPECT_EQ(t[0].timestamp_s, 2.0);
  EXPECT_EQ(t[1].world_from_camera.translation().x(), 10.0);
  // A scene folder with one seq-* folder opens it.
  const fs::path scene = ::objscan::testing::make_temp_dir("gt_scene");
  fs::create_directory(scene / "seq-01");
  write_pose(scene / "seq-01" / "frame-000000.pose.txt", 1);
  EXPECT_EQ(read_trajectory_or_scan(scene).size(), 1u);
}

TEST(GroundTruth, ReadsTumFolderFilesAndRejectsEmptyFolders) {
  const fs::path dir = ::objscan::testing::make_temp_dir("gt");
  std::ofstream(dir / "groundtruth.txt") << "# tum\n1.0 1 2 3 0 0 0 1\n";
  EXPECT_EQ(read_trajectory_or_scan(dir).size(), 1u);
  EXPECT_EQ(read_trajectory_or_scan(dir / "groundtruth.txt").size(), 1u);
  const fs::path empty = ::objscan::testing::make_temp_dir("gt_empty");
  EXPECT_THROW(read_trajectory_or_scan(empty), FormatError);
  EXPECT_THROW(read_trajectory_or_scan(empty / "missing.txt"), IoError);
  write_pose(empty / "frame-000001.pose.txt", 0);
  std::ofstream(empty / "frame-000002.pose.txt") << "1 0 0\n";
  EXPECT_THROW(read_trajectory_or_scan(empty), FormatError);
}

TEST(GroundTruth, ReadsTheGroundTruthOfARedwoodScan) {
  const fs::path dir = ::objscan::testing::make_temp_dir("gt_redwood");
  PinholeCamera cam;
  cam.width = 64, cam.height = 48, cam.cx = 31.5, cam.cy = 23.5, cam.fx = cam.fy = 50;
  std::mt19937_64 rng(4);
  std::vector<Pose> poses;
  {
    io::RedwoodWriter writer(dir / "scan.zip", cam);
    for (int i = 0; i < 3; ++i) {
      poses.push_back(::objscan::testing::random_pose(rng));
      writer.add(ImageRgb8(64, 48, Rgb8{10, 20, 30}), ImageU16(64, 48, 1000), 33333 * i, poses.back());
    }
    writer.close();
  }
  const Trajectory t = read_trajectory_or_scan(dir / "scan.zip");
  ASSERT_EQ(t.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t[i].timestamp_s, 0.033333 * i, 1e-9);  // the frames' capture times
    EXPECT_THAT(t[i].world_from_camera, ::objscan::testing::PoseNear(poses[i], 1e-9, 1e-9));
  }
}

// A TUM sequence's ground truth at its frames: the frames' numbers and times,
// so that a .log estimate (frame numbers) pairs with it as a TUM one does.
TEST(GroundTruth, TumSequenceGivesEachFrameItsNumberAndTime) {
  const fs::path tum = ::objscan::testing::fixtures_dir() / "io" / "tum_tiny";
  const Trajectory t = read_trajectory_or_scan(tum);  // 16x12 images: intrinsics do not matter here
  ASSERT_EQ(t.size(), 3u);
  const double t0 = 1305031102.0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(t[k].index, k);
    EXPECT_NEAR(t[k].timestamp_s, t0 + 0.1 + k / 30.0, 1e-6);  // the colour images' times
    EXPECT_NEAR(t[k].world_from_camera.translation().x(), 0.1 + k / 30.0, 1e-5);  // groundtruth.txt: x = t - t0
  }
  // The file itself: its poses as they are, numbered by position.
  const Trajectory raw = read_trajectory_or_scan(tum / "groundtruth.txt");
  EXPECT_GT(raw.size(), 3u);
  EXPECT_EQ(raw[1].index, 1);
}

TEST(GroundTruthShared, ReadsSevenScenesFolder) {
  OBJSCAN_REQUIRE_SHARED(dir, "7scenes-redkitchen");
  const Trajectory t = read_trajectory_or_scan(dir);
  ASSERT_EQ(t.size(), 500u);
  EXPECT_EQ(t.back().index, 499);
  EXPECT_TRUE(t[0].world_from_camera.isApprox(io::read_matrix_pose(dir / "frame-000000.pose.txt")));
}

}  // namespace
}  // namespace objscan::eval
