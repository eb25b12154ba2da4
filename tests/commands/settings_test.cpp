// The settings structs are the library's defaults, and convert to the
// library's options as the CLI always did.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/commands/evaluate.h"
#include "objscan/commands/integrate.h"
#include "objscan/commands/reconstruct.h"
#include "objscan/commands/scan.h"
#include "objscan/pipeline/report.h"

namespace objscan::commands {
namespace {

using ::testing::HasSubstr;

TEST(ReconstructSettings, DefaultsAreTheLibrarys) {
  const ReconstructSettings s;
  const pipeline::ReconstructOptions o = s.fast_options();
  pipeline::ReconstructOptions lib;
  lib.version = version();
  EXPECT_EQ(pipeline::options_json(o), pipeline::options_json(lib));
  const hifi::HifiOptions h = s.hifi_options();
  EXPECT_EQ(h.fragment.frames_per_fragment, hifi::FragmentOptions{}.frames_per_fragment);
  EXPECT_EQ(h.scene.voxel_size, scene::SceneRegistrationOptions{}.voxel_size);
  EXPECT_TRUE(h.resume);
  EXPECT_NO_THROW(s.check());
}

TEST(ReconstructSettings, FlagsSetTheirOptions) {
  ReconstructSettings s;
  s.voxel = 0.01;
  s.depth_max = 2.0;
  s.no_relocalise = true;
  s.odometry = "icp";
  s.pipeline = "hifi";
  s.global = "fgr";
  s.fragment_frames = 40;
  const hifi::HifiOptions h = s.hifi_options();
  EXPECT_EQ(h.tracker.tsdf.voxel_size_m, 0.01);
  EXPECT_EQ(h.tracker.preprocess.depth_max_m, 2.0);
  EXPECT_EQ(h.tracker.odometry.depth_max_m, 2.0);
  EXPECT_EQ(h.tracker.tsdf.depth_max_m, 2.0);
  EXPECT_FALSE(h.tracker.relocalise);
  EXPECT_EQ(h.tracker.odometry.method, odometry::Method::kIcp);
  EXPECT_EQ(h.scene.global_method, scene::GlobalMethod::kFgr);
  EXPECT_EQ(h.fragment.frames_per_fragment, 40);
  s.voxel = -1;
  try {
    s.check();
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("voxel_size_m"));  // the library's own check, as the CLI has always said
  }
}

TEST(ReconstructSettings, AutoColourCameraFollowsTheSource) {
  // No source: colour taken as registered.
  EXPECT_FALSE(ReconstructSettings{}.fast_options().tracker.preprocess.color_registration.enabled);
}

TEST(IntegrateSettings, DefaultsAreTheTsdfs) {
  const tsdf::TsdfOptions o = IntegrateSettings{}.tsdf_options();
  const tsdf::TsdfOptions lib;
  EXPECT_EQ(o.voxel_size_m, lib.voxel_size_m);
  EXPECT_EQ(o.sdf_trunc_m, lib.sdf_trunc_m);
  EXPECT_EQ(o.depth_max_m, lib.depth_max_m);
  EXPECT_EQ(o.point_to_plane, lib.point_to_plane);
  IntegrateSettings s;
  s.projective = true;
  EXPECT_FALSE(s.tsdf_options().point_to_plane);
}

TEST(ScanSettings, SourceOptions) {
  ScanSettings s;
  s.camera = "10,11,5,6";
  s.stride = 3;
  s.first = 4;
  s.format = "sens";
  s.depth_scale = 5000;
  const io::SourceOptions o = s.source_options();
  ASSERT_TRUE(o.camera.has_value());
  EXPECT_EQ(o.camera->fy, 11.0);
  EXPECT_EQ(o.frames.stride, 3);
  EXPECT_EQ(o.frames.first, 4);
  EXPECT_FALSE(o.frames.last.has_value());
  EXPECT_EQ(o.format, io::SourceFormat::kSens);
  EXPECT_EQ(o.depth_scale_per_m, 5000.0);
  s.camera = "1,2,3";
  EXPECT_THROW(s.source_options(), InvalidArgument);
  s.camera.clear();
  s.format = "nope";
  EXPECT_THROW(s.source_options(), InvalidArgument);
}

TEST(EvalSettings, TrajectoryOptions) {
  TrajEvalSettings s;
  const eval::TrajectoryEvalOptions o = s.eval_options();
  EXPECT_EQ(o.rpe.delta, eval::RpeOptions{}.delta);
  EXPECT_EQ(o.association.max_difference_s, 0.02);
  s.associate = "nearest";
  EXPECT_THROW(s.eval_options(), InvalidArgument);
  EXPECT_EQ(parse_association("index"), eval::Association::kIndex);
}

}  // namespace
}  // namespace objscan::commands
