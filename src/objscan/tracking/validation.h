// Does an odometry estimate hold? The tracker accepts a frame's pose only if
// the odometry converged on enough of the frame, agrees with the model where
// the frame sees it, with small residuals, on a well-conditioned system, to a
// motion a hand-held camera can make in the time between the frames.
// Anything else is reported with its reason instead of being fused as if it
// were true (the failure mode of frame-to-model trackers that the paper's
// pipeline hit on 969 of 1,781 scans).
//
// Object scans (the object fills 10-30% of the image, the rest is beyond the
// depth range, thin parts have few normals, each frame shows surface the
// model has not seen yet at low frame rates) differ from room scans in how
// much of the frame a correct estimate explains, not in how well it agrees
// where it can be compared. So the tests are relative:
//   - the explained share counts inliers among the pixels a term can use
//     (ICP: valid depth with a normal; photometric: with a gradient), the
//     better term counting for hybrid;
//   - the agreement counts, among the frame's points that found a model
//     surface, those within the sensor's noise of it (odometry::icp_agrees:
//     max(1 cm, 3 sigma_z), Nguyen 2012): surface the model has not seen
//     yet neither helps nor hurts;
//   - against the scan's own recent history (ValidationHistory): a wrong
//     estimate shows as a jump of the residuals or a drop of the agreement
//     next to the frames before it, whatever the sensor's noise.
// The thresholds were calibrated on labelled estimates: synthetic scans
// (orbits, object scans at strides 1-12, walls, floors, garbage frames)
// tracked and re-estimated from guesses 3-25 degrees and 5-35 cm off the
// truth, and every frame of 7-Scenes, ICL-NUIM and a RealSense scan
// (bench/calibrate_validation prints the confusion table).
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "objscan/core/se3.h"
#include "objscan/odometry/odometry.h"

namespace objscan::tracking {

enum class LossReason {
  kNone,              // the estimate holds
  kNoDepth,           // the frame has too little valid depth to track
  kOdometryFailed,    // too few correspondences or a numerical failure in the solver
  kTooFewInliers,     // the geometric (or photometric) term explains too little of the frame
  kPoorFit,           // where the frame sees the model, too little of it agrees with it
  kResidualTooHigh,   // the final residual is above what the sensor's noise explains
  kDegenerate,        // the normal equations are (near) singular: some motion is unobserved
  kImpossibleMotion,  // a jump no hand-held camera can make in the time between two frames
};
const char* to_string(LossReason reason);

struct ValidationOptions {
  // Inliers / usable pixels (ICP: valid depth with a normal; photometric:
  // with a gradient), of the ICP term for icp, the photometric for rgbd, the
  // better of the two for hybrid.
  double min_inlier_ratio = 0.15;
  int min_inliers = 300;            // and at least this many inliers (at the finest level used)
  // ICP agreement: of the points that found a model surface, the share
  // within the sensor's noise of it (icp and hybrid). 0.70: 7-Scenes at
  // 3.75 frames/s (6 degrees between frames) has right estimates at 0.746
  // where a scan's median is 0.88; on the labelled estimates 0.70 instead of
  // 0.75 accepts 2 more wrong ones of 522 (the drop against the scan's
  // median, max_agreement_drop, catches the rest).
  double min_agreement = 0.70;
  double max_icp_rmse_m = 0.03;     // largest accepted point-to-plane RMSE, metres (real Kinect data: up to ~1.6 cm)
  // Largest accepted photometric RMSE, intensity in [0, 1] (rgbd, and hybrid
  // where the photometric term has min_inliers pixels; real scans: <= 0.022).
  double max_rgbd_rmse = 0.06;
  bool reject_degenerate = true;    // treat OdometryResult::degenerate as a loss
  double max_speed_m_per_s = 2.4;   // camera speed (8 cm per frame at 30 Hz)
  double max_rotation_deg_per_s = 360.0;  // camera rotation speed (12 degrees per frame at 30 Hz)
  // Against ValidationHistory (once it holds min_history frames): the ICP
  // RMSE at most max_rmse_growth, the photometric RMSE at most
  // max_rgbd_rmse_growth times its recent median, the agreement at least
  // its recent median minus max_agreement_drop, and, between consecutive
  // frames (elapsed at most 1.5 times the recent median interval) where the
  // photometric term has min_inliers, its inlier ratio at least
  // 1 - max_rgbd_inlier_drop times its recent median: reference pixels that
  // no longer land on consistent depth and texture are the sign of a wrong
  // estimate that geometry alone cannot see, while blur at speed raises the
  // RMSE of a right one (7-Scenes at 5 frames/s: 4.5x). (After a gap the
  // reference is older, less of it is in view, and the test does not apply.)
  // On the labelled estimates of bench/calibrate_validation (synthetic
  // orbits, object scans at strides 2-6, a wall; 7-Scenes, ICL-NUIM, a
  // RealSense scan) growth 3 alone accepted 68 wrong of 241 and rejected 40
  // correct of 2838 and 2 real frames of 1125; growth 6 with a 15% inlier
  // drop: 26, 20, 0.
  double max_rmse_growth = 2.0;
  double max_rgbd_rmse_growth = 6.0;
  double max_agreement_drop = 0.2;
  double max_rgbd_inlier_drop = 0.15;
  int min_history = 5;

  // Throws InvalidArgument naming the field for unusable values.
  void check() const;
};

struct Verdict {
  LossReason reason = LossReason::kNone;
  std::string detail;  // the numbers behind the reason, for the report
  bool ok() const { return reason == LossReason::kNone; }
};

// ICP agreement: agreeing / associated points (0 when none associated).
double icp_agreement(const odometry::OdometryResult& result);

// The residuals and agreement of the last accepted frames of a scan, so that an
// estimate is judged against what this sensor gives on this scene.
class ValidationHistory {
 public:
  static constexpr std::size_t kWindow = 10;  // frames remembered

  // An accepted estimate spanning elapsed_s seconds.
  void add(const odometry::OdometryResult& accepted, double elapsed_s);
  std::size_t size() const { return count_ < kWindow ? count_ : kWindow; }
  // Medians over the remembered frames (0 when empty).
  double median_icp_rmse() const;
  double median_rgbd_rmse() const;
  double median_agreement() const;
  double median_rgbd_inlier_ratio() const;
  double median_interval_s() const;

 private:
  std::array<double, kWindow> icp_rmse_{}, rgbd_rmse_{}, agreement_{}, rgbd_ratio_{}, interval_s_{};
  std::size_t count_ = 0;
};

// Judges `result` (ref_from_cur spanning `elapsed_s` seconds: one frame
// interval when tracking, more when recovering from an older reference) for
// `method`, against `history` where it is given and full enough.
Verdict validate(const odometry::OdometryResult& result, odometry::Method method, double elapsed_s,
                 const ValidationOptions& options, const ValidationHistory* history = nullptr);

}  // namespace objscan::tracking
