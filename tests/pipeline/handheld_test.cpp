// Handheld reconstruction (pipeline/handheld.h) on synthetic handheld scans:
// the camera in the object's frame against the ground truth, the mesh
// against the object's analytic surface, the hands kept out of the mesh,
// and the stationary pipeline on the same scan as the baseline that fails.
#include "objscan/pipeline/handheld.h"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "objscan/eval/mesh_eval.h"
#include "objscan/eval/reference_surface.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/ply.h"
#include "objscan/synth/scenes.h"
#include "synth_source.h"
#include "testing/testing.h"

namespace objscan::pipeline {
namespace {

namespace fs = std::filesystem;
using testing::HandheldSource;

// The share of the mesh's area that is hand: within 1 cm of a hand's surface
// (any frame's, in the object's frame) and not on the object (farther than
// 3 mm from its surface: a mesh on the object under a grip is the object).
double hand_area_share(const TriangleMesh& mesh, const synth::HandheldSequence& seq) {
  const synth::Scene object = synth::make_scene(seq.object());
  std::vector<std::vector<synth::Primitive>> hands;
  for (std::size_t i = 0; i < seq.size(); i += 5) hands.push_back(seq.hands_in_object(i));
  double area = 0.0, hand = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d p = (a + b + c) / 3.0;
    area += A;
    if (std::abs(object.sdf(p)) < 0.003) continue;
    double d = 1e9;
    for (const auto& parts : hands)
      for (const synth::Primitive& q : parts) d = std::min(d, q.sdf(p));
    if (d < 0.01) hand += A;
  }
  return area > 0.0 ? hand / area : 0.0;
}

struct Outcome {
  ReconstructResult result;
  double ate_m = 0.0;
  eval::MeshEvaluation mesh;
  double hand_share = 0.0;
};

Outcome run(const std::string& object, bool handheld, const fs::path& out) {
  synth::HandheldOptions o;
  o.frames = 180;  // half a turn in 6 s
  o.turns = 0.5;
  HandheldSource source(object, o, 1.0);
  ReconstructOptions ro;
  ro.anchor_to_ground_truth = true;  // the object's frame: the mesh meets the reference
  Outcome r;
  r.result = handheld ? reconstruct_handheld(source, ro, {}, out) : reconstruct(source, ro, out);
  r.ate_m = eval::evaluate_trajectory(source.sequence().object_from_camera(), r.result.trajectory).ate_m.rmse;
  const TriangleMesh mesh = io::read_ply_mesh(r.result.mesh_path);
  eval::MeshEvalOptions mo;
  mo.samples = 100000;
  mo.threshold_m = 0.005;
  r.mesh =
      eval::evaluate_points(eval::evaluation_points(mesh, mo), eval::synth_reference_points("synth:" + object, mo), mo);
  r.hand_share = hand_area_share(mesh, source.sequence());
  std::printf("%s %s: %s, ATE %.2f mm, accuracy %.2f mm, completeness(5 mm) %.3f, hand %.4f\n", object.c_str(),
              handheld ? "handheld" : "stationary", to_string(r.result.status), 1e3 * r.ate_m,
              1e3 * r.mesh.accuracy_m.mean, r.mesh.recall, r.hand_share);
  return r;
}

TEST(Handheld, TheMugIsTrackedInItsOwnFrameAndMeshedWithoutHands) {
  const fs::path out = objscan::testing::make_temp_dir("handheld_mug");
  const Outcome r = run("mug", true, out);
  EXPECT_EQ(r.result.status, Status::kSuccess);
  EXPECT_EQ(r.result.frames_tracked, 180u);
  EXPECT_LT(r.ate_m, 0.004);                  // camera in the object's frame
  EXPECT_LT(r.mesh.accuracy_m.mean, 0.0015);  // mean distance to the analytic surface
  EXPECT_GT(r.mesh.recall, 0.5);              // of the mug's surface within 5 mm (half a turn: no bottom)
  EXPECT_LT(r.hand_share, 0.01);
  EXPECT_EQ(r.result.report["segmentation"]["frames_with_object"], 180);
  EXPECT_TRUE(fs::exists(out / "mesh.ply"));
}

TEST(Handheld, TheStationaryPipelineOnTheSameScanFollowsTheBackground) {
  const Outcome r = run("mug", false, objscan::testing::make_temp_dir("handheld_stationary"));
  // The still background holds the camera still: the object's motion is lost and smeared.
  EXPECT_GT(r.ate_m, 0.05);
  EXPECT_LT(r.mesh.recall, 0.5);
}

}  // namespace
}  // namespace objscan::pipeline
