// Frame pairs of the synth scenes with ground truth (320 x 240): every method
// recovers the motion where its term has information, fails where it has
// none, and says so (degenerate flag, stop reason).
#include <gtest/gtest.h>

#include "objscan/core/parallel.h"
#include "odometry_testing.h"
#include "testing/testing.h"

namespace objscan::odometry::testing {
namespace {

using objscan::testing::PoseNear;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Case {
  std::unique_ptr<synth::SequenceRenderer> seq;
  RgbdFrame ref, cur;
  Pose gt;
  std::unique_ptr<TsdfModel> model;
};

// Frames ref -> ref + gap of `path` (300 poses), the model of frames ref-8..ref.
Case make_case(const std::string& path, bool noise, const std::string& scene = "", std::size_t ref = 10,
               std::size_t gap = 3) {
  Case c;
  synth::PathOptions po;
  po.frames = 300;
  c.seq = std::make_unique<synth::SequenceRenderer>(
      synth::make_scene(scene.empty() ? synth::scene_for_path(path) : scene), synth::make_path(path, po),
      test_camera(), noise ? synth::NoiseOptions::carmine() : synth::NoiseOptions::none());
  c.ref = c.seq->render(ref);
  c.cur = c.seq->render(ref + gap);
  c.gt = c.ref.world_from_camera_gt->inverse() * *c.cur.world_from_camera_gt;
  c.model = tsdf_model(*c.seq, ref - 8, ref);
  return c;
}

OdometryResult run(const Case& c, Method m, bool with_model = true, OdometryOptions o = {}) {
  o.method = m;
  const PreparedFrame ref = prepare(c.ref, c.seq->camera(), o), cur = prepare(c.cur, c.seq->camera(), o);
  return estimate_motion(cur, ref, with_model ? &c.model->model : nullptr, Pose::Identity(), o);
}

const Case& clean_orbit() {
  static const Case c = make_case("orbit", false);
  return c;
}
const Case& noisy_orbit() {
  static const Case c = make_case("orbit", true);
  return c;
}

TEST(Pairs, EveryMethodRecoversAnOrbitStepWithoutNoise) {
  const Case& c = clean_orbit();
  ASSERT_GT(rotation_angle(c.gt), 3.0 * kDeg);  // a real motion: ~3.8 deg, ~7.6 cm
  for (Method m : {Method::kIcp, Method::kRgbd, Method::kHybrid}) {
    const OdometryResult r = run(c, m);
    EXPECT_THAT(r.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002)) << to_string(m);
    EXPECT_NE(r.stop, StopReason::kTooFewCorrespondences);
    EXPECT_FALSE(r.degenerate) << to_string(m) << " min eigenvalue " << r.min_eigenvalue;
  }
  // Frame-to-frame (no model): the reference frame's own maps.
  EXPECT_THAT(run(c, Method::kHybrid, false).ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  EXPECT_THAT(run(c, Method::kIcp, false).ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
}

TEST(Pairs, HybridAndPhotometricRecoverAnOrbitStepWithCarmineNoise) {
  const Case& c = noisy_orbit();
  for (Method m : {Method::kRgbd, Method::kHybrid}) {
    const OdometryResult r = run(c, m);
    EXPECT_THAT(r.ref_from_cur, PoseNear(c.gt, 0.1 * kDeg, 0.002)) << to_string(m);
    EXPECT_GT(r.rgbd.inlier_ratio, 0.8);
  }
}

TEST(Pairs, IcpRecoversAWallStepWithCarmineNoise) {
  // The relief of the wall constrains ICP in every direction.
  const Case c = make_case("wall", true);
  const OdometryResult r = run(c, Method::kIcp);
  EXPECT_THAT(r.ref_from_cur, PoseNear(c.gt, 0.3 * kDeg, 0.005));
  EXPECT_GT(r.icp.inlier_ratio, 0.3);
  EXPECT_LT(r.icp.rmse, 0.01);
}

TEST(Pairs, HybridBeatsIcpOnAFlatTexturedFloor) {
  const Case c = make_case("floor", false);
  const OdometryResult icp = run(c, Method::kIcp), hybrid = run(c, Method::kHybrid);
  EXPECT_THAT(hybrid.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  const double e_icp = translation_distance(icp.ref_from_cur, c.gt);
  const double e_hybrid = translation_distance(hybrid.ref_from_cur, c.gt);
  EXPECT_GT(e_icp, 0.01);  // the in-plane motion (~3.7 cm) is not seen by ICP
  EXPECT_GT(e_icp, 10.0 * e_hybrid);
  // ICP knows: the plane leaves 3 directions free.
  EXPECT_TRUE(icp.degenerate) << icp.min_eigenvalue;
  EXPECT_FALSE(hybrid.degenerate) << hybrid.min_eigenvalue;
  EXPECT_GT(hybrid.min_eigenvalue, 100.0 * icp.min_eigenvalue);
}

TEST(Pairs, PhotometricFailsWhereTheImageIsConstantWhileIcpSucceeds) {
  // make_scene("wall") is one flat colour, unlit: no image gradient at all.
  const Case c = make_case("wall", false);
  const OdometryResult rgbd = run(c, Method::kRgbd), icp = run(c, Method::kIcp), hybrid = run(c, Method::kHybrid);
  EXPECT_THAT(icp.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  EXPECT_THAT(hybrid.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  EXPECT_GT(translation_distance(rgbd.ref_from_cur, c.gt), 0.02);  // stays near the start
  EXPECT_TRUE(rgbd.degenerate) << rgbd.min_eigenvalue;
  EXPECT_FALSE(icp.degenerate) << icp.min_eigenvalue;
}

TEST(Pairs, TexturelessGeometryHybridNoWorseThanIcp) {
  const Case c = make_case("orbit", false, "textureless");
  const OdometryResult rgbd = run(c, Method::kRgbd), icp = run(c, Method::kIcp), hybrid = run(c, Method::kHybrid);
  EXPECT_THAT(icp.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  EXPECT_THAT(hybrid.ref_from_cur, PoseNear(c.gt, 0.2 * kDeg, 0.002));
  const double e_rgbd = translation_distance(rgbd.ref_from_cur, c.gt);
  const double e_icp = translation_distance(icp.ref_from_cur, c.gt);
  std::printf("textureless: rgbd %.2f mm %.4f deg, icp %.2f mm, hybrid %.2f mm\n", 1e3 * e_rgbd,
              rotation_distance(rgbd.ref_from_cur, c.gt) / kDeg, 1e3 * e_icp,
              1e3 * translation_distance(hybrid.ref_from_cur, c.gt));
  EXPECT_GT(e_rgbd, 3.0 * e_icp);
}

TEST(Pairs, EmptyFramesStopWithTooFewCorrespondences) {
  const PinholeCamera cam = test_camera();
  const ImageF depth(cam.width, cam.height, 0.0f), intensity(cam.width, cam.height, 0.5f);
  for (Method m : {Method::kIcp, Method::kRgbd, Method::kHybrid}) {
    OdometryOptions o;
    o.method = m;
    PreparedFrame a, b;
    prepare_frame(depth, intensity, cam, o, a);
    prepare_frame(depth, intensity, cam, o, b);
    const Pose guess = se3_exp((Vector6d() << 0.01, 0, 0, 0.02, 0, 0).finished());
    const OdometryResult r = estimate_motion(a, b, nullptr, guess, o);
    EXPECT_EQ(r.stop, StopReason::kTooFewCorrespondences) << to_string(m);
    EXPECT_TRUE(r.ref_from_cur.isApprox(guess));
    EXPECT_EQ(r.iterations, 0);
    EXPECT_TRUE(r.degenerate);
  }
}

TEST(Pairs, DeterministicBitForBitAndAcrossThreadCounts) {
  const Case& c = noisy_orbit();
  const OdometryResult a = run(c, Method::kHybrid), b = run(c, Method::kHybrid);
  EXPECT_EQ(a.ref_from_cur.matrix(), b.ref_from_cur.matrix());
  EXPECT_EQ(a.information, b.information);
  OdometryResult one, one_again, two;
  {
    const ThreadLimit limit(1);
    one = run(c, Method::kHybrid);
    one_again = run(c, Method::kHybrid);
  }
  {
    const ThreadLimit limit(2);
    two = run(c, Method::kHybrid);
  }
  EXPECT_EQ(one.ref_from_cur.matrix(), one_again.ref_from_cur.matrix());
  EXPECT_EQ(one.ref_from_cur.matrix(), two.ref_from_cur.matrix());
  EXPECT_EQ(one.iterations, two.iterations);
}

}  // namespace
}  // namespace objscan::odometry::testing

namespace objscan::odometry::testing {
namespace {

// The model raycast at another pose than the reference (ModelMaps::
// model_from_ref: after a gap, where the motion predicts the camera): a step
// of 12 frames (~14 degrees) from a prediction 4 cm and 3 degrees off gives
// the estimate the model at the reference pose gives; taking those maps as
// seen from the reference camera does not.
TEST(Pairs, ModelRaycastAtAPredictedPoseRecoversALargeStep) {
  Case c = make_case("orbit", true, "", 20, 12);
  ASSERT_GT(rotation_angle(c.gt), 10.0 * kDeg);
  const Pose world_from_ref = *c.ref.world_from_camera_gt;
  // The prediction: the true pose, 4 cm and 3 degrees off.
  const Pose predicted = *c.cur.world_from_camera_gt * se3_exp((Vector6d() << 0.03, -0.04, 0.02, 0.03, 0.02, -0.02).finished());
  tsdf::RaycastMaps maps;
  c.model->volume.raycast(c.seq->camera(), predicted, maps);
  ModelMaps at_prediction{&maps.vertex_in_camera, &maps.normal_in_camera, c.seq->camera()};
  at_prediction.model_from_ref = predicted.inverse() * world_from_ref;
  OdometryOptions o;
  const PreparedFrame ref = prepare(c.ref, c.seq->camera(), o), cur = prepare(c.cur, c.seq->camera(), o);
  const Pose guess = world_from_ref.inverse() * predicted;
  const OdometryResult r = estimate_motion(cur, ref, &at_prediction, guess, o);
  EXPECT_THAT(r.ref_from_cur, PoseNear(c.gt, 0.5 * kDeg, 0.005));
  // The same model taken as seen from the reference camera (no pose) is wrong.
  ModelMaps unposed = at_prediction;
  unposed.model_from_ref = Pose::Identity();
  const OdometryResult wrong = estimate_motion(cur, ref, &unposed, guess, o);
  EXPECT_GT(translation_distance(wrong.ref_from_cur, c.gt), 0.02);
  const OdometryResult at_ref = estimate_motion(cur, ref, &c.model->model, guess, o);
  EXPECT_THAT(r.ref_from_cur, PoseNear(at_ref.ref_from_cur, 0.2 * kDeg, 0.002));
}

}  // namespace
}  // namespace objscan::odometry::testing
