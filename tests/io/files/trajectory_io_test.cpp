#include "objscan/io/trajectory_io.h"

#include <unistd.h>

#include <fstream>
#include <random>
#include <sstream>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "testing/testing.h"

namespace objscan::io {
namespace {

namespace fs = std::filesystem;
using ::objscan::testing::PoseNear;
using ::testing::HasSubstr;

Trajectory random_trajectory(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Trajectory traj;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    p.index = i;
    p.timestamp_s = 1305031102.160407 + 0.0333 * i;
    p.world_from_camera = testing::random_pose(rng);
    traj.push_back(p);
  }
  return traj;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Runs fn, expects a FormatError whose message contains every needle.
template <typename Fn>
void expect_format_error(Fn&& fn, const std::vector<std::string>& needles) {
  try {
    fn();
    FAIL() << "no FormatError";
  } catch (const FormatError& e) {
    for (const auto& n : needles) EXPECT_THAT(e.what(), HasSubstr(n));
  }
}

TEST(TrajectoryIo, TumRoundTripIsExact) {
  const fs::path dir = testing::make_temp_dir("traj");
  const Trajectory traj = random_trajectory(50, 1);
  write_tum_trajectory(dir / "t.txt", traj);
  const Trajectory back = read_tum_trajectory(dir / "t.txt");
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(back[i].timestamp_s, traj[i].timestamp_s);
    EXPECT_EQ(back[i].index, static_cast<std::int64_t>(i));
    EXPECT_THAT(back[i].world_from_camera, PoseNear(traj[i].world_from_camera, 1e-12, 1e-12));
  }
  EXPECT_FALSE(fs::exists(dir / ("t.txt.tmp." + std::to_string(::getpid()))));
}

TEST(TrajectoryIo, TumCarriesTheFrameNumbersInCommentLines) {
  const fs::path dir = testing::make_temp_dir("traj");
  Trajectory traj = random_trajectory(4, 3);
  const std::int64_t numbers[] = {500, 503, 507, 510};  // a scan subsampled from frame 500
  for (std::size_t i = 0; i < traj.size(); ++i) traj[i].index = numbers[i];
  Trajectory unstamped = traj;  // a scan without capture times: timestamp = frame number
  for (auto& p : unstamped) p.timestamp_s = static_cast<double>(p.index);
  for (const Trajectory* t : {&traj, &unstamped}) {
    write_tum_trajectory(dir / "t.txt", *t);
    const Trajectory back = read_trajectory(dir / "t.txt");
    ASSERT_EQ(back.size(), t->size());
    for (std::size_t i = 0; i < t->size(); ++i) {
      EXPECT_EQ(back[i].index, numbers[i]);
      EXPECT_EQ(back[i].timestamp_s, (*t)[i].timestamp_s);
    }
    // Still TUM for other tools: every line a '#' comment or 8 numbers.
    const std::string text = read_file(dir / "t.txt");
    std::size_t pose_lines = 0, start = 0;
    for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
      const std::string line = text.substr(start, nl - start);
      if (line.starts_with("#")) continue;
      ++pose_lines;
      std::istringstream in(line);
      double v;
      int n = 0;
      while (in >> v) ++n;
      EXPECT_EQ(n, 8) << line;
    }
    EXPECT_EQ(pose_lines, t->size());
    EXPECT_THAT(text, HasSubstr("# frame 507\n"));
  }
}

TEST(TrajectoryIo, TumOfOtherToolsIsNumberedByPositionAndMixesAreErrors) {
  const fs::path dir = testing::make_temp_dir("traj");
  // "# frame ..." comments that are not a lone integer are other comments.
  write_text(dir / "other.txt", "# frame rate 30 Hz\n1.0 0 0 0 0 0 0 1\n# frame: 7\n2.0 0 0 0 0 0 0 1\n");
  const Trajectory t = read_tum_trajectory(dir / "other.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].index, 0);
  EXPECT_EQ(t[1].index, 1);
  write_text(dir / "mix.txt", "# frame 5\n1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0 1\n");
  expect_format_error([&] { read_tum_trajectory(dir / "mix.txt"); }, {"mix.txt:3:", "no frame number"});
  write_text(dir / "mix2.txt", "1.0 0 0 0 0 0 0 1\n# frame 6\n2.0 0 0 0 0 0 0 1\n");
  expect_format_error([&] { read_tum_trajectory(dir / "mix2.txt"); }, {"mix2.txt:3:", "earlier ones have none"});
}

TEST(TrajectoryIo, LogRoundTripIsExact) {
  const fs::path dir = testing::make_temp_dir("traj");
  Trajectory traj = random_trajectory(20, 2);
  for (auto& p : traj) p.timestamp_s = static_cast<double>(p.index);
  write_log_trajectory(dir / "t.log", traj);
  const Trajectory back = read_trajectory(dir / "t.log");
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(back[i].index, traj[i].index);
    EXPECT_EQ(back[i].timestamp_s, traj[i].timestamp_s);
    EXPECT_TRUE(back[i].world_from_camera.isApprox(traj[i].world_from_camera, 1e-12));
  }
}

TEST(TrajectoryIo, TumAcceptsCommentsBlankLinesTabsAndCommas) {
  const fs::path dir = testing::make_temp_dir("traj");
  write_text(dir / "t.txt",
             "# comment\n\n1.5 1 2 3 0 0 0 1\r\n  # indented comment\n2.5\t4,5,6\t0 0 1 0\n");
  const Trajectory t = read_trajectory(dir / "t.txt");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].timestamp_s, 1.5);
  EXPECT_EQ(t[1].index, 1);
  EXPECT_TRUE(t[1].world_from_camera.translation().isApprox(Eigen::Vector3d(4, 5, 6)));
  // qz = 1: a half turn about z.
  EXPECT_NEAR(rotation_angle(t[1].world_from_camera), M_PI, 1e-12);
  EXPECT_NEAR(t[1].world_from_camera.rotation()(0, 0), -1.0, 1e-12);
}

TEST(TrajectoryIo, MalformedTumNamesFileAndLine) {
  const fs::path dir = testing::make_temp_dir("traj");
  write_text(dir / "bad.txt", "# c\n1 0 0 0 0 0 0 1\n2 0 0 x 0 0 0 1\n");
  expect_format_error([&] { read_tum_trajectory(dir / "bad.txt"); }, {"bad.txt:3:", "not a number"});
  write_text(dir / "short.txt", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  expect_format_error([&] { read_tum_trajectory(dir / "short.txt"); }, {"short.txt:2:", "found 7"});
  write_text(dir / "zeroq.txt", "1 0 0 0 0 0 0 0\n");
  expect_format_error([&] { read_tum_trajectory(dir / "zeroq.txt"); }, {"zeroq.txt:1:", "quaternion"});
}

TEST(TrajectoryIo, EmptyFilesAreFormatErrors) {
  const fs::path dir = testing::make_temp_dir("traj");
  write_text(dir / "empty.txt", "");
  write_text(dir / "comments.txt", "# only\n# comments\n");
  write_text(dir / "empty.log", "\n");
  expect_format_error([&] { read_trajectory(dir / "empty.txt"); }, {"empty.txt", "no poses"});
  expect_format_error([&] { read_trajectory(dir / "comments.txt"); }, {"comments.txt", "no poses"});
  expect_format_error([&] { read_trajectory(dir / "empty.log"); }, {"empty.log", "no poses"});
  EXPECT_THROW(read_trajectory(dir / "missing.txt"), IoError);
}

TEST(TrajectoryIo, MalformedLogNamesFileAndLine) {
  const fs::path dir = testing::make_temp_dir("traj");
  write_text(dir / "trunc.log", "0 0 1\n1 0 0 0\n0 1 0 0\n");
  expect_format_error([&] { read_log_trajectory(dir / "trunc.log"); }, {"trunc.log:", "ends inside"});
  write_text(dir / "row.log", "0 0 1\n1 0 0 0\n0 1 0\n0 0 1 0\n0 0 0 1\n");
  expect_format_error([&] { read_log_trajectory(dir / "row.log"); }, {"row.log:3:", "4 numbers"});
  write_text(dir / "last.log", "0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n");
  expect_format_error([&] { read_log_trajectory(dir / "last.log"); }, {"last.log:5:", "(0 0 0 1)"});
  write_text(dir / "hdr.log", "0 0\n");
  expect_format_error([&] { read_log_trajectory(dir / "hdr.log"); }, {"hdr.log:1:", "id id frame"});
}

TEST(TrajectoryIo, MatrixPoseIsProjectedOntoSo3) {
  const fs::path dir = testing::make_temp_dir("traj");
  // A rotation scaled by 0.9999, like the 7-Scenes poses, with trailing tabs.
  write_text(dir / "pose.txt",
             " 0.9999\t 0\t 0\t 1.5\t\n 0\t 0.9999\t 0\t 2\t\n 0\t 0\t 0.9999\t 3\t\n 0\t 0\t 0\t 1\t\n");
  const Pose p = read_matrix_pose(dir / "pose.txt");
  EXPECT_TRUE(p.rotation().isApprox(Eigen::Matrix3d::Identity(), 1e-14));
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(1.5, 2, 3)));
  write_text(dir / "extra.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n5\n");
  expect_format_error([&] { read_matrix_pose(dir / "extra.txt"); }, {"extra.txt:5:"});
}

TEST(TrajectoryIo, DetectsFormatByExtensionOrContent) {
  const fs::path dir = testing::make_temp_dir("traj");
  write_text(dir / "a.traj", "0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  write_text(dir / "b.traj", "# t\n0 0 0 0 0 0 0 1\n");
  EXPECT_EQ(detect_trajectory_format(dir / "a.traj"), TrajectoryFormat::kLog);
  EXPECT_EQ(detect_trajectory_format(dir / "b.traj"), TrajectoryFormat::kTum);
  EXPECT_EQ(read_trajectory(dir / "a.traj").size(), 1u);
  EXPECT_EQ(read_trajectory(dir / "b.traj").size(), 1u);
}

TEST(TrajectoryIoShared, ReadsTumTrajectories) {
  OBJSCAN_REQUIRE_SHARED(dir, "tum-trajectories/test/data");
  const Trajectory gt = read_trajectory(dir / "freiburg1_xyz-groundtruth.txt");
  EXPECT_EQ(gt.size(), 3000u);  // 3003 lines, 3 of them comments
  EXPECT_DOUBLE_EQ(gt.front().timestamp_s, 1305031098.6659);
  EXPECT_TRUE(gt.front().world_from_camera.translation().isApprox(Eigen::Vector3d(1.3563, 0.6305, 1.6380)));
  EXPECT_EQ(read_trajectory(dir / "freiburg1_xyz-rgbdslam.txt").size(), 788u);
  EXPECT_EQ(read_trajectory(dir / "fr2_desk_groundtruth.txt").size(), 20957u);
  EXPECT_EQ(read_trajectory(dir / "fr2_desk_ORB_kf_mono.txt").size(), 157u);
}

TEST(TrajectoryIoShared, ReadsLogTrajectories) {
  OBJSCAN_REQUIRE_SHARED(rgbd, "open3d-testdata/RGBD/trajectory.log");
  const Trajectory t = read_trajectory(rgbd);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[2].index, 2);
  EXPECT_NEAR(t[0].world_from_camera.translation().z(), 2.1264800183565487, 1e-12);
  OBJSCAN_REQUIRE_SHARED(icl, "icl-nuim-livingroom1-clean/test_scene/trajectory.log");
  const Trajectory t2 = read_trajectory(icl);
  ASSERT_EQ(t2.size(), 211u);
  EXPECT_EQ(t2.back().index, 210);
  EXPECT_THAT(t2.front().world_from_camera, PoseNear(Pose::Identity(), 1e-9, 1e-9));
}

TEST(TrajectoryIoShared, ReadsSevenScenesPose) {
  OBJSCAN_REQUIRE_SHARED(pose, "7scenes-redkitchen/frame-000000.pose.txt");
  const Pose p = read_matrix_pose(pose);
  EXPECT_NEAR((p.rotation().transpose() * p.rotation() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(p.translation().x(), -0.34045634, 1e-8);
}

}  // namespace
}  // namespace objscan::io
