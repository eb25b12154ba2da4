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
// When validation fails the tracker recovers: it aligns each new frame
// against the model and frame of the last good pose (no integration
// meanwhile), from the constant-velocity guess and, failing that, from no
// motion; where that fails too, against the model raycast at the pose the
// motion predicts and (relocalisation) at keyframe poses, each aligned with
// the same objective (ICP against that view of the model, photometric
// against the last good frame) and the same validation. If nothing holds for recovery_s
// seconds (or recovery_frames frames), the scan is lost at the first frame
// that failed, with its reason; the tracker then stops. The frames rejected
// before tracking resumed form a gap (FrameReport::gap_closed), never fused
// at a guessed pose.
//
// Time between frames: their timestamps, or index / frame_rate_hz for scans
// without timestamps; validation's motion limits are per second.
//
// The world frame is the first frame's camera (or set_initial_pose()). Deterministic for a given
// input and thread count.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
  // The scan is lost when tracking has not held again for longer than
  // recovery_s seconds since the last good frame, or (if > 0) after more
  // than recovery_frames rejected frames; it holds again once resume_frames
  // frames in a row are accepted (until then a frame accepted now and then,
  // each verified on its own and fused, does not stop the clock).
  double recovery_s = 3.0;
  int recovery_frames = 0;
  int resume_frames = 3;
  // Frames per second of a scan without timestamps (index steps per second);
  // 0: the frames' timestamp_s are capture times.
  double frame_rate_hz = 0.0;
  // Relocalisation while recovering: besides the pose the constant velocity
  // predicts, the model seen from up to keyframes_per_attempt keyframe poses
  // (kept every 10 cm or 10 degrees), at most every relocalise_interval_s.
  bool relocalise = true;
  int keyframes_per_attempt = 6;
  double relocalise_interval_s = 0.15;
  double min_valid_depth = 0.05;       // a frame with less valid depth (fraction of pixels) is not tracked
  bool constant_velocity = true;       // initialise with the last motion (else identity)
  // Evaluation only: composed onto every accepted step's estimate
  // (world_from_cur = world_from_ref * ref_from_cur * injected_drift) to
  // simulate biased odometry, e.g. to test loop closure. Identity in real use.
  Pose injected_drift = Pose::Identity();

  // Throws InvalidArgument naming the field (and checks the nested options).
  void check() const;
};

// Frames per second assumed for frames without capture times (timestamps
// that do not advance, e.g. 7-Scenes' and Open3D's layouts) unless
// TrackerOptions::frame_rate_hz says: the slowest rate of common recorders
// (Open3D's RealSense recorder writing PNGs runs at 5-15 Hz), so that the
// per-second motion limits never reject what a hand can do between two
// frames of such a scan.
inline constexpr double kAssumedFrameRateHz = 5.0;

// Seconds from frame a to frame b (index and timestamp_s of each): their
// index difference at options.frame_rate_hz when set, else their
// timestamps, else (timestamps that do not advance) the index difference
// at kAssumedFrameRateHz.
double seconds_between(const TrackerOptions& options, std::int64_t index_a, double time_a_s, std::int64_t index_b,
                       double time_b_s);

// How far apart two poses are: 10 cm or 10 degrees count as 1.
double pose_distance(const Pose& a, const Pose& b);

// Wall time of the stages for one frame, milliseconds.
struct StageTimes {
  double preprocess_ms = 0.0;  // gating, bilateral filter, intensity
  double prepare_ms = 0.0;     // odometry::prepare_frame (pyramids, maps)
  double odometry_ms = 0.0;    // odometry::estimate_motion
  double integrate_ms = 0.0;   // TSDF integration
  double raycast_ms = 0.0;     // the model for the next frame
};

// Frames rejected between two accepted ones: skipped, not fused.
struct Gap {
  std::int64_t first_index = 0, last_index = 0;  // the rejected frames (inclusive)
  std::size_t frames = 0;                        // how many
  double seconds = 0.0;                          // from the last good frame to the one that resumed tracking
  LossReason reason = LossReason::kNone;         // why the first of them was rejected
  std::string detail;
  bool relocalised = false;                      // tracking resumed by relocalisation (else by odometry)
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
  int attempts = 0;                    // odometry runs (initial guesses) tried for this frame
  bool relocalisation_tried = false;   // keyframe poses were searched for this frame
  bool relocalised = false;            // the pose was found by relocalisation
  std::optional<Gap> gap_closed;       // this frame resumed tracking after a gap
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
  std::optional<LossInfo> pending_failure() const {
    return recovery_ ? std::optional<LossInfo>(recovery_->first) : std::nullopt;
  }
  // The gaps tracking resumed after, in order.
  const std::vector<Gap>& gaps() const { return gaps_; }
  // While recovering (or lost): the frames rejected since the last good one.
  std::optional<Gap> open_gap() const;
  // The accepted poses, in frame order (timestamp_s from the frames).
  const Trajectory& trajectory() const { return trajectory_; }
  const tsdf::TsdfVolume& volume() const { return volume_; }
  const PinholeCamera& camera() const { return camera_; }
  const PinholeCamera& model_camera() const { return model_camera_; }
  const TrackerOptions& options() const { return options_; }
  // The model as last raycast (at the last good pose, model_camera()'s size).
  const tsdf::RaycastMaps& model() const { return model_; }
  // The accepted frames' residuals and agreement the next frame is judged against.
  const ValidationHistory& history() const { return history_; }

 private:
  bool initialise(const RgbdFrame& frame);
  // Odometry from each initial guess in turn until one validates.
  Verdict estimate(const Pose& velocity_guess, double elapsed_s);
  void accept(const RgbdFrame& frame, const Pose& world_from_camera, std::int64_t intervals);
  void reject(const RgbdFrame& frame, Verdict verdict);
  // Recovery after the odometry from the last good pose failed: the model
  // raycast at each candidate pose in turn (recovery_candidates), aligned
  // to and validated; true if one held (the frame is then accepted).
  bool recover(const RgbdFrame& frame, const Pose& guess, double elapsed_s, Verdict& verdict);
  std::vector<Pose> recovery_candidates(const Pose& guess, double elapsed_s, bool& searched);
  bool try_model_at(const Pose& world_from_model, double elapsed_s, Verdict& verdict);
  // The mean step per index over the last accepted frames (after a gap).
  const Pose& mean_velocity();
  // Seconds from the reference frame to `frame`.
  double seconds_since_reference(const RgbdFrame& frame) const;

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
  Pose mean_velocity_ = Pose::Identity();
  std::int64_t reference_index_ = 0;             // frame index of the reference
  double reference_time_s_ = 0.0;                // its timestamp_s
  ValidationHistory history_;                    // the accepted frames' residuals and agreement
  tsdf::RaycastMaps candidate_model_;            // the model at a recovery candidate's pose
  std::optional<double> last_relocalisation_s_;  // elapsed_s of the episode's last attempt
  bool relocalised_in_recovery_ = false;         // a frame of the open recovery was relocalised
  std::vector<Pose> keyframes_;                  // world_from_camera every 10 cm or 10 degrees of motion
  std::size_t relocalisation_round_ = 0;         // attempts in this recovery (which keyframes to try)
  bool initialised_ = false;
  TrackState state_ = TrackState::kTracking;
  // Failures since tracking last held: open until resume_frames frames in a
  // row are accepted again (a frame accepted now and then does not end it).
  struct Recovery {
    LossInfo first;                   // the first failure
    std::int64_t start_index = 0;     // the last good frame before it (the clock's origin)
    double start_time_s = 0.0;
    std::int64_t last_failed_index = 0;
    double last_failed_s = 0.0;       // seconds from the start to the last failed frame
    std::size_t failed = 0;           // frames rejected
    int held = 0;                     // frames accepted in a row since the last failure
    double resumed_s = 0.0;           // seconds from the start to the first of those
  };
  std::optional<Recovery> recovery_;
  std::optional<LossInfo> loss_;
  std::int64_t first_offered_index_ = 0;         // before the first accepted frame: the clock's origin
  double first_offered_time_s_ = 0.0;
  std::vector<Gap> gaps_;
  Trajectory trajectory_;
  FrameReport report_;
};

}  // namespace objscan::tracking
