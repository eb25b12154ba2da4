// The recordings through the CLI: `objscan info` on each format, `objscan
// eval traj --gt scan.sens` (its poses are the scan's ground truth), and bad
// input as one line naming the file (skips without the built binary).
#include <algorithm>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "recordings_testing.h"

namespace objscan::io::recordings {
namespace {

using objscan::testing::CliRun;
using ::testing::HasSubstr;

#define REQUIRE_BINARY()                                            \
  if (!std::filesystem::exists(objscan::testing::objscan_binary())) \
  GTEST_SKIP() << "the objscan binary is not built (OBJSCAN_BINARY)"

nlohmann::json info(const std::string& args) {
  const CliRun r = objscan::testing::run_objscan("info --json " + args);
  EXPECT_EQ(r.code, 0) << r.out;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(CliRecordings, InfoOnEachFormat) {
  REQUIRE_BINARY();
  nlohmann::json j = info(recording("realsense_lz4.bag").string());
  EXPECT_EQ(j["format"], "realsense-bag");
  EXPECT_EQ(j["frames"]["ok"], 3);
  EXPECT_EQ(j["camera"]["width"], 16);
  EXPECT_DOUBLE_EQ(j["depth_scale_per_m"].get<double>(), 1000.0);
  EXPECT_NEAR(j["timestamps"]["duration_s"].get<double>(), 2 / 30.0, 1e-6);
  j = info("--stride 2 " + recording("realsense_bz2.bag").string());
  EXPECT_EQ(j["frames"]["read"], 2);
  j = info("--camera 20,20,7.5,7.5 " + recording("elasticfusion.klg").string());
  EXPECT_EQ(j["format"], "klg");
  EXPECT_EQ(j["frames"]["ok"], 3);
  EXPECT_EQ(j["frames"]["bad"], 1);
  j = info(recording("scannet.sens").string());
  EXPECT_EQ(j["format"], "sens");
  EXPECT_EQ(j["frames_with_ground_truth"], 2);
}

TEST(CliRecordings, SensPosesAreTheGroundTruth) {
  REQUIRE_BINARY();
  // The scan's own poses (frames 0 and 2) as a TUM estimate: zero error (two
  // poses: too few to align, compared as they are).
  const auto dir = objscan::testing::make_temp_dir("cli_sens_gt");
  std::ofstream(dir / "est.txt") << "# frame 0\n2.0 0 0 0.5 0 0 0 1\n"
                                 << "# frame 2\n2.066666 0.2 0 0.5 0 0 0.0998334 0.9950042\n";
  const CliRun r =
      objscan::testing::run_objscan("eval traj --json --align none --delta 1 --delta-unit frames --gt " +
                                    recording("scannet.sens").string() + " --est " + (dir / "est.txt").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["matched"], 2);
  EXPECT_LT(j["ate_m"]["rmse"].get<double>(), 1e-5);
}

TEST(CliRecordings, BadInputIsOneLineNamingTheFile) {
  REQUIRE_BINARY();
  const auto truncated = edited_copy("scannet.sens", [](std::string& b) { b.resize(900); });
  for (const auto& p : {truncated, recording("realsense_depth_only.bag")}) {
    const CliRun r = objscan::testing::run_objscan("info " + p.string());
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr(p.string() + ": "));
  }
}

}  // namespace
}  // namespace objscan::io::recordings
