// `objscan info` end to end, when the binary has been built
// (OBJSCAN_BINARY is set by ctest; the test skips without it).
#include <cstdio>
#include <cstdlib>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frames_testing.h"
#include "testing/testing.h"

namespace objscan::io {
namespace {

using namespace testing_frames;

using objscan::testing::CliRun;

// The built CLI (testing.h), empty if it does not exist.
std::filesystem::path objscan_binary() {
  const std::filesystem::path bin = objscan::testing::objscan_binary();
  return std::filesystem::exists(bin) ? bin : std::filesystem::path();
}

CliRun run_info(const std::string& args) {
  if (objscan_binary().empty()) return {};
  return objscan::testing::run_objscan("info " + args);
}

#define REQUIRE_BINARY() \
  if (objscan_binary().empty()) GTEST_SKIP() << "the objscan binary is not built (OBJSCAN_BINARY)"

TEST(CliInfo, JsonOnFixture) {
  REQUIRE_BINARY();
  const CliRun r = run_info("--json " + io_fixture("sevenscenes_tiny").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "7scenes");
  EXPECT_EQ(j["frames"]["read"], 3);
  EXPECT_EQ(j["frames"]["missing"], nlohmann::json::array({2}));
  EXPECT_EQ(j["camera"]["width"], 16);
  EXPECT_DOUBLE_EQ(j["camera"]["fx"].get<double>(), 14.0);
}

TEST(CliInfo, CameraAndDepthScaleOptions) {
  REQUIRE_BINARY();
  const CliRun r = run_info("--json --camera 14,15,7.5,5.5 --depth-scale 1000 " + io_fixture("tum_tiny").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["camera"]["fy"].get<double>(), 15.0);
  EXPECT_DOUBLE_EQ(j["depth_scale_per_m"].get<double>(), 1000.0);
  EXPECT_NEAR(j["timestamps"]["duration_s"].get<double>(), 2.0 / 30.0, 1e-6);
}

// --stride/--first/--last: the facts of the subset (frames, numbers, duration).
TEST(CliInfo, ReportsTheSelectedFrames) {
  REQUIRE_BINARY();
  const std::string tum = " --camera 14,14,7.5,5.5 " + io_fixture("tum_tiny").string();
  CliRun r = run_info("--json --stride 2" + tum);
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"]["listed"], 2);  // frames 0 and 2 of 0, 1, 2
  EXPECT_EQ(j["frames"]["read"], 2);
  EXPECT_EQ(j["frames"]["first_index"], 0);
  EXPECT_EQ(j["frames"]["last_index"], 2);
  EXPECT_TRUE(j["frames"]["missing_count"].is_null());  // the stride's gaps are no loss
  EXPECT_EQ(j["frames"]["selection"], nlohmann::json({{"stride", 2}, {"first", nullptr}, {"last", nullptr}}));
  EXPECT_NEAR(j["timestamps"]["duration_s"].get<double>(), 2.0 / 30.0, 1e-6);
  EXPECT_NEAR(j["timestamps"]["rate_hz"].get<double>(), 15.0, 1e-3);
  r = run_info("--json --first 1" + tum);
  ASSERT_EQ(r.code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"]["read"], 2);
  EXPECT_EQ(j["frames"]["first_index"], 1);
  EXPECT_EQ(j["frames"]["missing_count"], 0);
  EXPECT_NEAR(j["timestamps"]["duration_s"].get<double>(), 1.0 / 30.0, 1e-6);
  // 7-Scenes frames 0, 1, 3: the range [1, 3] misses frame 2, whatever the selection.
  r = run_info("--first 1 --last 3 " + io_fixture("sevenscenes_tiny").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("selection     frames 1..3\n"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("frame numbers 1..3, missing: 2\n"));
  r = run_info("--stride 0 " + io_fixture("sevenscenes_tiny").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, ::testing::HasSubstr("sevenscenes_tiny: frame stride 0 must be at least 1"));
}

TEST(CliInfo, ErrorsAreOneLineAndExitOne) {
  REQUIRE_BINARY();
  const auto p = io_fixture("bad/truncated.zip").string();
  const CliRun r = run_info(p);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, ::testing::StartsWith("objscan: error: " + p));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  EXPECT_EQ(run_info("--camera 1,2,3 " + io_fixture("tum_tiny").string()).code, 1);
}

}  // namespace
}  // namespace objscan::io
