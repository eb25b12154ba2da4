// `objscan integrate` end to end on a small synthetic Redwood scan written by
// `objscan synth` (skipped when the binary has not been built).
#include <cstdio>
#include <filesystem>
#include <string>


#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/ply.h"
#include "testing/testing.h"

namespace objscan::tsdf {
namespace {

namespace fs = std::filesystem;

using objscan::testing::CliRun;

CliRun objscan(const std::string& args) { return objscan::testing::run_objscan(args); }

class CliIntegrate : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(objscan::testing::objscan_binary())) GTEST_SKIP() << "objscan is not built";
    dir_ = objscan::testing::make_temp_dir("cli_integrate");
    const CliRun synth = objscan("synth --frames 24 --width 160 --height 120 --noise none -o " + (dir_ / "scan.zip").string());
    ASSERT_EQ(synth.code, 0) << synth.out;
  }
  fs::path dir_;
};

TEST_F(CliIntegrate, FusesAScanAtItsOwnPosesIntoAColouredMesh) {
  const fs::path mesh = dir_ / "mesh.ply";
  const fs::path preview = dir_ / "preview";
  const CliRun r = objscan("integrate " + (dir_ / "scan.zip").string() + " --voxel 0.01 -o " + mesh.string() +
                           " --preview " + preview.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const io::PlyInfo info = io::read_ply_info(mesh);
  EXPECT_GT(info.vertex_count, 1000u);
  EXPECT_GT(info.face_count, 1000u);
  EXPECT_TRUE(info.has_colors && info.has_normals);
  EXPECT_EQ(info.encoding, io::PlyEncoding::kBinaryLittleEndian);
  const auto report = nlohmann::json::parse(read_file(dir_ / "mesh.report.json"));
  EXPECT_EQ(report["frames"]["integrated"], 24);
  EXPECT_EQ(report["options"]["voxel_size_m"], 0.01);
  EXPECT_GT(report["blocks"].get<int>(), 0);
  EXPECT_EQ(report["mesh"]["triangles"].get<std::size_t>(), info.face_count);
  // Previews: 4 views from the frames' poses (first and last included) and an overview, colour | shading.
  for (const char* name : {"view_0000.png", "view_0023.png", "overview.png"}) {
    ImageRgb8 img;
    ASSERT_NO_THROW(io::read_color_image(preview / name, img)) << name;
    EXPECT_EQ(img.width(), 2 * 160);
    EXPECT_EQ(img.height(), 120);
  }
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(preview)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 5u);
}

TEST_F(CliIntegrate, TumPosesAreMatchedByTimestamp) {
  const fs::path mesh = dir_ / "tum.ply";
  const CliRun r = objscan("integrate " + (dir_ / "scan.zip").string() + " --poses " + (dir_ / "scan.gt.txt").string() +
                        " --voxel 0.01 -o " + mesh.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto report = nlohmann::json::parse(read_file(dir_ / "tum.report.json"));
  EXPECT_EQ(report["frames"]["integrated"], 24);
  EXPECT_EQ(report["pose_matching"], "nearest timestamp");
}

// --stride/--first/--last: only the selected frames are fused, at their own
// poses (the scan's, or TUM poses matched by the frames' own times).
TEST_F(CliIntegrate, FusesTheSelectedFramesOnly) {
  const std::string scan = (dir_ / "scan.zip").string();
  CliRun r = objscan("integrate " + scan + " --stride 3 --first 2 --last 20 --voxel 0.01 -o " + (dir_ / "sub.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto report = nlohmann::json::parse(read_file(dir_ / "sub.report.json"));
  EXPECT_EQ(report["frames"]["integrated"], 7);  // 2, 5, ..., 20
  EXPECT_EQ(report["frames"]["skipped_no_pose"], 0);
  EXPECT_EQ(report["selection"], nlohmann::json({{"stride", 3}, {"first", 2}, {"last", 20}}));
  r = objscan("integrate " + scan + " --stride 3 --poses " + (dir_ / "scan.gt.txt").string() + " --voxel 0.01 -o " +
              (dir_ / "sub_tum.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  report = nlohmann::json::parse(read_file(dir_ / "sub_tum.report.json"));
  EXPECT_EQ(report["frames"]["integrated"], 8);  // 1, 4, ..., 22
  EXPECT_EQ(report["frames"]["skipped_no_pose"], 0);
  r = objscan("integrate " + scan + " --first 30 -o " + (dir_ / "none.ply").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("no frame selected"), std::string::npos) << r.out;
}

// --color-camera: auto leaves a registered scan's colour alone (synth), an
// explicit colour camera resamples it (and the report says which).
TEST_F(CliIntegrate, ColourIsRegisteredToDepthWhereAsked) {
  const std::string scan = (dir_ / "scan.zip").string();
  CliRun r = objscan("integrate " + scan + " --voxel 0.01 -o " + (dir_ / "auto.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir_ / "auto.report.json"))["color_registration"], "none");
  r = objscan("integrate " + scan + " --voxel 0.01 --color-camera 131.25,131.25,79.5,59.5,0.05,0,0 -o " +
              (dir_ / "shifted.ply").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto reg = nlohmann::json::parse(read_file(dir_ / "shifted.report.json"))["color_registration"];
  EXPECT_EQ(reg["fx"], 131.25);
  EXPECT_EQ(reg["depth_to_color_m"][0], 0.05);
  // The same geometry, other colours: a 5 cm offset moves every texel.
  const TriangleMesh a = io::read_ply_mesh(dir_ / "auto.ply"), b = io::read_ply_mesh(dir_ / "shifted.ply");
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  ASSERT_EQ(a.colors.size(), b.colors.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.colors.size(); ++i) differ += !(a.colors[i] == b.colors[i]);
  EXPECT_GT(differ, a.colors.size() / 2);
  r = objscan("integrate " + scan + " --color-camera bogus -o " + (dir_ / "bad.ply").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("colour registration 'bogus'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "bad.ply"));
}

TEST_F(CliIntegrate, BadInputEndsWithOneClearLine) {
  CliRun r = objscan("integrate " + (dir_ / "scan.zip").string() + " --voxel -1 -o " + (dir_ / "x.ply").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("voxel_size_m"), std::string::npos) << r.out;
  r = objscan("integrate " + (dir_ / "scan.zip").string() + " -o " + (dir_ / "x.obj").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(".ply"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "x.ply"));
}

}  // namespace
}  // namespace objscan::tsdf
