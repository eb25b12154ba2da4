// Frame-to-model tracking (KinectFusion, Newcombe et al. 2011, sec. 3; the
// system of Choi et al. 2016, sec. 4): per frame
//   1. preprocess (preprocess.h): depth range, invalid values, bilateral filter;
//   2. odometry::prepare_frame: pyramids, vertex and normal maps;
//   3. odometry::estimate_motion against the model (the TSDF raycast at the
//      previous pose, ICP term) and the previous frame (photometric term),
//      from a constant-velocity guess;
//   4. validation (validation.h); if the estimate holds:
//   5. integrate the frame into the TSDF at the new pose, and
//   6. raycast the model at that pose for the next frame.
// When validation fails the tracker recovers: for up to recovery_frames frames
// it aligns each new frame against the model and frame of the last good pose
// (no integration meanwhile). If none holds, the scan is lost at the first
// frame that failed, with its reason; the tracker then stops.
//
// The world frame is the first frame's camera (or set_initial_pose()). Deterministic for a given
// input and thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/se3.h"
#include "objscan/core/trajectory.h"
#include "objscan/odometry/odometry.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tracking/validation.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tracking {

enum class TrackState {
  kTracking,    // the last frame's pose was estimated, accepted and fused
  kRecovering,  // the last frame failed; trying again from the last good pose
  kLost,        // recovery failed: the scan is lost, nothing more is tracked
};
const char* to_string(TrackState state);

// The tracker's model: Open3D's TSDF defaults but a 3 cm truncation (Open3D:
// 4 cm). A band wider than a thin part (a chair leg, a seat) mixes its two
// sides, which biases the model surface that ICP aligns to. Synth orbit, 300
// frames, 640x480: ATE 2.76 / 1.31 / 0.88 mm (noise off) for 4 / 3 / 2 cm;
// Carmine noise 1.22 mm at 3 cm; 7-Scenes redkitchen 3.40 / 3.51 / 3.75 cm.
inline tsdf::TsdfOptions default_model_options() {
  tsdf::TsdfOptions o;
  o.sdf_trunc_m = 0.03;
  return o;
}

struct TrackerOptions {
  odometry::OdometryOptions odometry;  // the objective (1) and its solver
  PreprocessOptions preprocess;        // depth gating and filtering
  tsdf::TsdfOptions tsdf = default_model_options();  // the model (its depth range should match preprocess's)
  ValidationOptions validation;        // when an estimate holds
  // Raycast resolution / frame resolution: 0.125 is 80x60 for 640x480.
  // ICP's points come from the 320x240 level (OdometryOptions::
  // icp_finest_level) and are matched to the model's planes; a coarser model
  // only spaces those planes' samples. ATE at 0.25 / 0.125: 7-Scenes
  // redkitchen 3.519 / 3.536 cm, ICL-NUIM 1.238 / 1.241 cm (vs Open3D's
  // trajectory), synth tabletop orbits 1.31 / 1.29 (noise off), 1.18 / 0.88 (Carmine),
  // 1.84 / 1.44, 0.82 / 0.62 mm, floor 0.75 / 0.76, textureless 2.60 / 2.36,
  // wall 0.53 / 0.91 mm; the raycast costs 12.5 / 6.5 ms per frame.
  double model_scale = 0.125;
  int recovery_frames = 10;            // frames to try against the last good pose before the scan is lost
  double min_valid_depth = 0.05;       // a frame with less valid depth (fraction of pixels) is not tracked
  bool constant_velocity = true;       // initialise with the last motion (else identity)
  // Evaluation only: composed onto every accepted step's estimate
  // (world_from_cur = world_from_ref * ref_from_cur * injected_drift) to
  // simulate biased odometry, e.g. to test loop closure. Identity in real use.
  Pose injected_drift = Pose::Identity();

  // Throws InvalidArgument naming the field (and checks the nested options).
  void check() const;
};

// Wall time of the stages for one frame, milliseconds.
struct StageTimes {
  double preprocess_ms = 0.0;  // gating, bilateral filter, intensity
  double prepare_ms = 0.0;     // odometry::prepare_frame (pyramids, maps)
  double odometry_ms = 0.0;    // odometry::estimate_motion
  double integrate_ms = 0.0;   // TSDF integration
  double raycast_ms = 0.0;     // the model for the next frame
};

// What track() did with one frame.
struct FrameReport {
  std::int64_t index = 0;              // RgbdFrame::index
  double timestamp_s = 0.0;            // RgbdFrame::timestamp_s
  TrackState state = TrackState::kTracking;  // after this frame
  bool accepted = false;               // the pose held and the frame was fused
  Pose world_from_camera = Pose::Identity();  // the estimate (meaningful if accepted)
  Verdict verdict;                     // why the estimate was rejected (ok if accepted)
  odometry::OdometryResult odometry;   // the solver's result (identity for the first frame)
  StageTimes times;
};

// Where and why a scan was lost.
struct LossInfo {
  std::int64_t frame_index = 0;  // the first frame of the failure that recovery could not repair
  LossReason reason = LossReason::kNone;
  std::string detail;
};

class Tracker {
 public:
  // Throws InvalidArgument for bad options or camera.
  Tracker(const PinholeCamera& camera, const TrackerOptions& options);

  // The pose of the first frame (default: identity, the world is the first
  // camera). Call before the first track(), e.g. with the scan's ground truth
  // so that the model and trajectory share the ground truth's world frame.
  void set_initial_pose(const Pose& world_from_first_camera) { initial_pose_ = world_from_first_camera; }

  // Tracks one frame (depth and colour of camera()'s size). After the scan is
  // lost it returns at once with state kLost and accepted false.
  const FrameReport& track(const RgbdFrame& frame);

  TrackState state() const { return state_; }
  const std::optional<LossInfo>& loss() const { return loss_; }
  // While recovering: the failure recovery is trying to repair.
  const std::optional<LossInfo>& pending_failure() const { return first_failure_; }
  // The accepted poses, in frame order (timestamp_s from the frames).
  const Trajectory& trajectory() const { return trajectory_; }
  const tsdf::TsdfVolume& volume() const { return volume_; }
  const PinholeCamera& camera() const { return camera_; }
  const PinholeCamera& model_camera() const { return model_camera_; }
  const TrackerOptions& options() const { return options_; }
  // The model as last raycast (at the last good pose, model_camera()'s size).
  const tsdf::RaycastMaps& model() const { return model_; }

 private:
  bool initialise(const RgbdFrame& frame);
  void accept(const RgbdFrame& frame, const Pose& world_from_camera, std::int64_t intervals);
  void reject(const RgbdFrame& frame, Verdict verdict);

  PinholeCamera camera_, model_camera_;
  TrackerOptions options_;
  tsdf::TsdfVolume volume_;
  tsdf::RaycastOptions raycast_options_;
  PreprocessedFrame pre_;
  RgbdFrame registered_;                         // the frame with registered colour (color_registration only)
  odometry::PreparedFrame current_, reference_;  // reference: the last accepted frame
  tsdf::RaycastMaps model_;                      // the model at the last accepted pose
  odometry::OdometryWorkspace workspace_;
  Pose initial_pose_ = Pose::Identity();
  Pose world_from_reference_ = Pose::Identity();
  Pose velocity_ = Pose::Identity();             // reference_from_current of the last accepted step
  std::int64_t reference_index_ = 0;             // frame index of the reference
  bool initialised_ = false;
  TrackState state_ = TrackState::kTracking;
  std::optional<LossInfo> first_failure_;        // the failure recovery is trying to repair
  std::optional<LossInfo> loss_;
  int failed_in_a_row_ = 0;
  Trajectory trajectory_;
  FrameReport report_;
};

}  // namespace objscan::tracking
