#include "objscan/inspect/tracker_signals.h"

#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "testing/testing.h"

namespace objscan::inspect {
namespace {

const char* kHeader =
    "index,timestamp_s,state,accepted,reason,icp_valid,icp_usable,icp_associated,icp_inliers,icp_rmse_mm,"
    "rgbd_valid,rgbd_usable,rgbd_warped,rgbd_inliers,rgbd_rmse,icp_agreeing,min_eigenvalue,iterations,stop,step_cm,"
    "step_deg\n";

std::string row(int index, bool accepted, int usable, int inliers, double rmse_mm, double step_cm) {
  return fmt::format("{},{:.3f},tracking,{},{},1,{},{},{},{:.3f},1,100,90,80,0.02,1,0.5,10,converged,{:.3f},0.5\n",
                     index, index / 30.0, accepted ? 1 : 0, accepted ? "" : "too few inliers", usable, usable, inliers,
                     rmse_mm, step_cm);
}

TEST(TrackerSignals, ReadsReportAndFrameLog) {
  const auto dir = objscan::testing::make_temp_dir("tracker_signals");
  {
    std::ofstream f(dir / "frames.csv");
    f << kHeader << row(1, true, 0, 0, 0.0, 0.0);  // the first frame: no odometry, left out
    for (int i = 2; i <= 21; ++i) f << row(i, true, 1000, 800 + i, 2.0 + 0.1 * i, i == 10 ? 4.5 : 0.5);
    f << row(22, false, 1000, 100, 9.0, 12.0);  // rejected: left out of the statistics
  }
  const nlohmann::json report = {{"status", "success"},
                                 {"frames", {{"read", 22}, {"tracked", 21}, {"rejected", 1}}},
                                 {"gaps", {{{"seconds", 0.4}, {"resumed", true}, {"relocalised", true}}}}};
  const TrackerSignals s = read_tracker_signals(report, dir / "frames.csv");
  EXPECT_EQ(s.status, "success");
  EXPECT_EQ(s.pipeline, "fast");
  EXPECT_EQ(s.frames_read, 22u);
  EXPECT_NEAR(s.rejected_share, 1.0 / 22.0, 1e-12);
  EXPECT_EQ(s.gaps, 1u);
  EXPECT_EQ(s.relocalisations, 1u);
  EXPECT_DOUBLE_EQ(s.longest_gap_s, 0.4);
  ASSERT_TRUE(s.has_frame_log);
  EXPECT_NEAR(s.median_inlier_ratio, 0.812, 0.0015);
  EXPECT_NEAR(s.max_step_cm, 4.5, 1e-9);
  EXPECT_GT(s.high_icp_rmse_mm, s.median_icp_rmse_mm);
  EXPECT_LE(s.high_icp_rmse_mm, 4.1 + 1e-9);  // the rejected frame's 9 mm is not among them
}

TEST(TrackerSignals, HifiLossesAndUnplacedFragments) {
  const nlohmann::json report = {
      {"status", "lost"},
      {"pipeline", "hifi"},
      {"frames", {{"read", 300}, {"tracked", 250}}},
      {"tracking_losses", {{{"fragment", 1}, {"frame", 140}, {"reason", "too few inliers"}}}},
      {"unplaced", {{{"fragment", 2}}}}};
  const TrackerSignals s = read_tracker_signals(report, "/nonexistent/frames.csv");
  EXPECT_EQ(s.pipeline, "hifi");
  EXPECT_EQ(s.tracking_losses, 1u);
  EXPECT_EQ(s.unplaced_fragments, 1u);
  ASSERT_TRUE(s.lost_at);
  EXPECT_EQ(*s.lost_at, 140);
  EXPECT_FALSE(s.has_frame_log);
}

TEST(TrackerSignals, MalformedFrameLogNamesTheFile) {
  const auto dir = objscan::testing::make_temp_dir("tracker_signals_bad");
  {
    std::ofstream f(dir / "frames.csv");
    f << kHeader << "1,0.0,tracking\n";
  }
  try {
    read_tracker_signals(nlohmann::json::object(), dir / "frames.csv");
    FAIL() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
  }
}

}  // namespace
}  // namespace objscan::inspect
