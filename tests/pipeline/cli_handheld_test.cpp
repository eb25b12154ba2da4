// objscan reconstruct --mode on real recordings and synth --path handheld
// through the CLI: the mode detector's decisions, the masks, bad options.
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "testing/testing.h"

namespace {

namespace fs = std::filesystem;
using objscan::testing::run_objscan;

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The mode reconstruct --mode auto decides for a scan (one frame reconstructed).
std::string detected_mode(const fs::path& scan, const std::string& name) {
  const fs::path out = objscan::testing::make_temp_dir("mode_" + name);
  const auto r = run_objscan("reconstruct " + scan.string() + " -o " + out.string() + " --max-frames 1");
  EXPECT_TRUE(r.code == 0 || r.code == 3) << r.out;
  const nlohmann::json report = read_json(out / "report.json");
  EXPECT_EQ(report["mode"]["requested"], "auto");
  return report["mode"]["used"].get<std::string>();
}

TEST(CliHandheld, ModeDetectionOnTheRealRecordings) {
  OBJSCAN_REQUIRE_SHARED(kitchen, "7scenes-redkitchen");
  OBJSCAN_REQUIRE_SHARED(icl, "icl-nuim-livingroom1-clean");
  OBJSCAN_REQUIRE_SHARED(cup, "handheld-cup-realsense");
  EXPECT_EQ(detected_mode(kitchen, "kitchen"), "stationary");
  EXPECT_EQ(detected_mode(icl, "icl"), "stationary");
  EXPECT_EQ(detected_mode(cup, "cup"), "handheld");
}

TEST(CliHandheld, SynthHandheldScanIsReconstructedInHandheldModeWithMasks) {
  const fs::path dir = objscan::testing::make_temp_dir("cli_handheld");
  const std::string scan = (dir / "bottle.zip").string();
  auto r = run_objscan("synth --path handheld --scene bottle --frames 90 -o " + scan + " --save-masks " +
                       (dir / "truth").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir / "truth" / "000001.png"));
  EXPECT_TRUE(fs::exists(dir / "bottle.gt.log"));
  const fs::path out = dir / "out";
  r = run_objscan("reconstruct " + scan + " -o " + out.string() + " --save-masks " + (dir / "masks").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("mode: handheld"), std::string::npos) << r.out;
  const nlohmann::json report = read_json(out / "report.json");
  EXPECT_EQ(report["mode"]["used"], "handheld");
  EXPECT_EQ(report["segmentation"]["frames"], 90);
  EXPECT_EQ(report["options"]["tsdf"]["voxel_size_m"], 0.001);
  for (int i = 1; i <= 90; ++i) EXPECT_TRUE(fs::exists(dir / "masks" / fmt::format("{:06d}.png", i))) << i;
}

TEST(CliHandheld, BadHandheldOptionsAreOneLineErrors) {
  const fs::path dir = objscan::testing::make_temp_dir("cli_handheld_bad");
  auto r = run_objscan("synth --path handheld --scene wall --frames 5 -o " + (dir / "x.zip").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--path handheld turns an object"), std::string::npos) << r.out;
  r = run_objscan("reconstruct nowhere.zip -o " + (dir / "o").string() + " --glove pink");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("glove must be r,g,b"), std::string::npos) << r.out;
  r = run_objscan("reconstruct nowhere.zip -o " + (dir / "o").string() + " --mode sideways");
  EXPECT_NE(r.code, 0);
}

}  // namespace
