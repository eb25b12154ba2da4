// objscan inspect as a user runs it: on a reconstruction folder, on
// something that is not one, and with --json.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/image_codec.h"
#include "testing/testing.h"

namespace objscan::inspect {
namespace {

namespace fs = std::filesystem;
using objscan::testing::run_objscan;

TEST(CliInspect, InspectsAReconstructionFolder) {
  const fs::path dir = objscan::testing::make_temp_dir("cli_inspect");
  const std::string scan = (dir / "scan.zip").string(), out = (dir / "out").string();
  ASSERT_EQ(run_objscan("synth --frames 40 --speed 0.15 --width 320 --height 240 --seed 2 -o " + scan).code, 0);
  ASSERT_EQ(run_objscan("reconstruct " + scan + " -o " + out).code, 0);
  const auto r = run_objscan("inspect " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("accept (score"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_file(fs::path(out) / "inspection.json"));
  EXPECT_EQ(j["verdict"], "accept");
  EXPECT_EQ(j["scan"], scan);
  EXPECT_GT(j["consistency"]["frames_measured"].get<int>(), 5);
  ImageRgb8 thumb;
  io::read_color_image(fs::path(out) / "thumbnail.png", thumb);
  EXPECT_EQ(thumb.width(), 256);
  EXPECT_EQ(thumb.height(), 256);

  const auto js = run_objscan("inspect " + out + " --json --no-thumbnail --thumbnail-size 64");
  ASSERT_EQ(js.code, 0) << js.out;
  EXPECT_EQ(nlohmann::json::parse(js.out)["thumbnail"], nullptr);
  fs::remove_all(dir);
}

TEST(CliInspect, NotAReconstructionFolderIsOneClearError) {
  const fs::path dir = objscan::testing::make_temp_dir("cli_inspect_bad");
  const auto r = run_objscan("inspect " + dir.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find((dir / "report.json").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a reconstruction folder"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "inspection.json"));
  write_file_atomic(dir / "report.json", "{not json");
  const auto bad = run_objscan("inspect " + dir.string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("not valid JSON"), std::string::npos) << bad.out;
  EXPECT_EQ(run_objscan("inspect " + dir.string() + " --min-within 2").code, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace objscan::inspect
