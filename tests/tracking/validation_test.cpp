// Validation: each way an odometry estimate can fail is caught with its reason.
#include <numbers>

#include <gtest/gtest.h>

#include "objscan/tracking/validation.h"

namespace objscan::tracking {
namespace {

using odometry::Method;

odometry::OdometryResult good_result() {
  odometry::OdometryResult r;
  r.ref_from_cur = se3_exp((Vector6d() << 0.01, 0.0, 0.0, 0.01, 0.0, 0.0).finished());
  r.icp = {5000, 4500, 0.8, 0.003, 0.003};
  r.icp.agreeing = 4800;
  r.rgbd = {6000, 5000, 0.7, 0.02, 0.02};
  r.min_eigenvalue = 0.5;
  return r;
}

TEST(Validation, AGoodEstimateHolds) {
  EXPECT_TRUE(validate(good_result(), Method::kHybrid, 1, {}).ok());
  EXPECT_TRUE(validate(good_result(), Method::kRgbd, 1, {}).ok());
}

TEST(Validation, EachFailureHasItsReason) {
  const ValidationOptions o;
  auto r = good_result();
  r.stop = odometry::StopReason::kTooFewCorrespondences;
  EXPECT_EQ(validate(r, Method::kHybrid, 1, o).reason, LossReason::kOdometryFailed);
  r = good_result();
  r.icp.inlier_ratio = 0.1;
  EXPECT_EQ(validate(r, Method::kIcp, 1, o).reason, LossReason::kTooFewInliers);
  EXPECT_TRUE(validate(r, Method::kRgbd, 1, o).ok());  // rgbd is judged by its own term
  r = good_result();
  r.icp.rmse = 0.05;
  EXPECT_EQ(validate(r, Method::kHybrid, 1, o).reason, LossReason::kResidualTooHigh);
  r = good_result();
  r.degenerate = true;
  EXPECT_EQ(validate(r, Method::kHybrid, 1, o).reason, LossReason::kDegenerate);
  ValidationOptions lax = o;
  lax.reject_degenerate = false;
  EXPECT_TRUE(validate(r, Method::kHybrid, 1, lax).ok());
}

TEST(Validation, JumpsNoHandHeldCameraMakesAreRejectedScaledByTheTime) {
  const ValidationOptions o;
  const double frame_s = 1.0 / 30.0;
  auto r = good_result();
  r.ref_from_cur.translation() = Eigen::Vector3d(0.0, 0.0, 1.5 * o.max_speed_m_per_s * frame_s);
  EXPECT_EQ(validate(r, Method::kHybrid, frame_s, o).reason, LossReason::kImpossibleMotion);
  EXPECT_TRUE(validate(r, Method::kHybrid, 2 * frame_s, o).ok());  // over two frames it is possible
  EXPECT_TRUE(validate(r, Method::kHybrid, 0.2, o).ok());          // and at 5 Hz
  r = good_result();
  r.ref_from_cur.linear() =
      so3_exp(Eigen::Vector3d(0.0, 1.2 * o.max_rotation_deg_per_s * frame_s * std::numbers::pi / 180.0, 0.0));
  EXPECT_EQ(validate(r, Method::kHybrid, frame_s, o).reason, LossReason::kImpossibleMotion);
}

// Against the scan's recent frames (issue 19's calibration): blur raises a
// right estimate's photometric RMSE (4.5x its median on 7-Scenes at 5
// frames/s) and is accepted; reference pixels that stop landing on the
// frame's depth and texture between consecutive frames are a wrong estimate,
// while after a gap (an older reference, less of it in view) they are not.
TEST(Validation, AgainstTheRecentFramesBlurPassesAndLostTexturedSupportDoesNot) {
  const ValidationOptions o;
  const double frame_s = 1.0 / 30.0;
  auto sharp = good_result();
  sharp.rgbd.rmse = 0.008;  // 6.6x is still below the absolute limit
  ValidationHistory h;
  for (int i = 0; i < o.min_history; ++i) h.add(sharp, frame_s);
  auto r = sharp;
  EXPECT_TRUE(validate(r, Method::kHybrid, frame_s, o, &h).ok());
  r.rgbd.rmse = 4.5 * sharp.rgbd.rmse;
  EXPECT_TRUE(validate(r, Method::kHybrid, frame_s, o, &h).ok());
  r.rgbd.rmse = 1.1 * o.max_rgbd_rmse_growth * sharp.rgbd.rmse;
  ASSERT_LT(r.rgbd.rmse, o.max_rgbd_rmse);
  EXPECT_EQ(validate(r, Method::kHybrid, frame_s, o, &h).reason, LossReason::kResidualTooHigh);
  r = good_result();
  r.rgbd.inlier_ratio = 0.9 * (1.0 - o.max_rgbd_inlier_drop) * good_result().rgbd.inlier_ratio;
  const Verdict v = validate(r, Method::kHybrid, frame_s, o, &h);
  EXPECT_EQ(v.reason, LossReason::kPoorFit);
  EXPECT_NE(v.detail.find("photometric inliers"), std::string::npos) << v.detail;
  EXPECT_TRUE(validate(r, Method::kHybrid, 10 * frame_s, o, &h).ok());  // after a gap
  EXPECT_TRUE(validate(r, Method::kHybrid, frame_s, o).ok());           // without history
  r.rgbd.inliers = o.min_inliers - 1;                                   // too few photometric inliers to judge by
  EXPECT_TRUE(validate(r, Method::kHybrid, frame_s, o, &h).ok());
  r = good_result();
  r.rgbd.inlier_ratio = 1.1 * (1.0 - o.max_rgbd_inlier_drop) * good_result().rgbd.inlier_ratio;
  EXPECT_TRUE(validate(r, Method::kHybrid, frame_s, o, &h).ok());
}

}  // namespace
}  // namespace objscan::tracking
