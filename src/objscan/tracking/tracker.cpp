#include "objscan/tracking/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan::tracking {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// T with its rotation projected back onto SO(3): products of poses drift off
// it by rounding, and Isometry3d::inverse() (a transpose) then amplifies the
// drift frame after frame through the velocity guess.
Pose orthonormalised(const Pose& T) {
  Pose out = T;
  out.linear() = project_to_so3(T.linear());
  return out;
}

// The constant-velocity guess over n frame intervals: velocity^n on the manifold.
Pose extrapolate(const Pose& velocity, std::int64_t n) {
  if (n == 1) return velocity;
  return se3_exp(static_cast<double>(n) * se3_log(velocity));
}

}  // namespace

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::kTracking: return "tracking";
    case TrackState::kRecovering: return "recovering";
    case TrackState::kLost: return "lost";
  }
  return "?";
}

void TrackerOptions::check() const {
  odometry.check();
  preprocess.check();
  tsdf.check();
  validation.check();
  require(std::isfinite(model_scale) && model_scale > 0.1 && model_scale <= 1.0,
          "tracker model_scale must be in (0.1, 1], got {}", model_scale);
  require(recovery_frames >= 0, "tracker recovery_frames must be >= 0, got {}", recovery_frames);
  require(std::isfinite(min_valid_depth) && min_valid_depth >= 0.0 && min_valid_depth < 1.0,
          "tracker min_valid_depth must be in [0, 1), got {}", min_valid_depth);
  require(injected_drift.matrix().allFinite() &&
              (injected_drift.linear() - project_to_so3(injected_drift.linear())).norm() < 1e-6,
          "tracker injected_drift must be a rigid transform");
}

Tracker::Tracker(const PinholeCamera& camera, const TrackerOptions& options)
    : camera_(camera), options_(options), volume_((options.check(), options.tsdf)) {
  camera_.check();
  model_camera_ = options_.model_scale == 1.0 ? camera_ : camera_.scaled(options_.model_scale);
  raycast_options_.depth_min_m = options_.tsdf.depth_min_m;
  raycast_options_.depth_max_m = options_.tsdf.depth_max_m;
  raycast_options_.compute_colors = false;
}

bool Tracker::initialise(const RgbdFrame& frame) {
  if (valid_depth_fraction(pre_.depth_m) < options_.min_valid_depth) return false;
  std::swap(current_, reference_);
  accept(frame, initial_pose_, 1);
  initialised_ = true;
  return true;
}

// Fuses the frame at its pose, raycasts the model there; the frame becomes the reference.
void Tracker::accept(const RgbdFrame& frame, const Pose& world_from_camera, std::int64_t intervals) {
  auto t0 = Clock::now();
  if (pre_.color.empty()) {
    volume_.integrate(frame, camera_, world_from_camera);
  } else {
    // Fuse the colour registered to depth (preprocess.h), not the raw one.
    registered_.depth_m = frame.depth_m;
    std::swap(registered_.color, pre_.color);
    volume_.integrate(registered_, camera_, world_from_camera);
  }
  report_.times.integrate_ms = ms_since(t0);
  t0 = Clock::now();
  volume_.raycast_near(model_camera_, world_from_camera, frame.depth_m, camera_, model_, raycast_options_);
  report_.times.raycast_ms = ms_since(t0);
  // The step per frame interval; after a gap of n frames, (ref^-1 cur)^(1/n).
  if (initialised_) {
    const Pose step = world_from_reference_.inverse() * world_from_camera;
    velocity_ = orthonormalised(intervals == 1 ? step : se3_exp(se3_log(step) / static_cast<double>(intervals)));
  }
  world_from_reference_ = world_from_camera;
  reference_index_ = frame.index;
  state_ = TrackState::kTracking;
  failed_in_a_row_ = 0;
  first_failure_.reset();
  report_.accepted = true;
  report_.world_from_camera = world_from_camera;
  trajectory_.push_back({frame.timestamp_s, frame.index, world_from_camera});
}

void Tracker::reject(const RgbdFrame& frame, Verdict verdict) {
  if (!first_failure_) first_failure_ = LossInfo{frame.index, verdict.reason, verdict.detail};
  ++failed_in_a_row_;
  report_.verdict = std::move(verdict);
  state_ = failed_in_a_row_ > options_.recovery_frames ? TrackState::kLost : TrackState::kRecovering;
  if (state_ == TrackState::kLost) loss_ = first_failure_;
}

const FrameReport& Tracker::track(const RgbdFrame& frame) {
  report_ = FrameReport{};
  report_.index = frame.index;
  report_.timestamp_s = frame.timestamp_s;
  if (state_ == TrackState::kLost) {
    report_.state = state_;
    return report_;
  }
  require(frame.depth_m.width() == camera_.width && frame.depth_m.height() == camera_.height,
          "tracker: frame {} is {}x{}, the camera {}x{}", frame.index, frame.depth_m.width(), frame.depth_m.height(),
          camera_.width, camera_.height);
  auto t0 = Clock::now();
  preprocess(frame, camera_, options_.preprocess, pre_);
  report_.times.preprocess_ms = ms_since(t0);
  t0 = Clock::now();
  odometry::prepare_frame(pre_.depth_filtered_m, pre_.intensity, camera_, options_.odometry, current_);
  report_.times.prepare_ms = ms_since(t0);
  if (!initialised_) {
    if (!initialise(frame)) reject(frame, {LossReason::kNoDepth, "no frame to start from"});
    report_.state = state_;
    return report_;
  }
  const double valid = valid_depth_fraction(pre_.depth_m);
  if (valid < options_.min_valid_depth) {
    reject(frame, {LossReason::kNoDepth, fmt::format("{:.1f}% valid depth", 100.0 * valid)});
    report_.state = state_;
    return report_;
  }
  // Constant velocity (the last step) over the frames since the reference.
  const std::int64_t n = std::max<std::int64_t>(1, frame.index - reference_index_);
  const Pose guess = options_.constant_velocity ? extrapolate(velocity_, n) : Pose::Identity();
  const odometry::ModelMaps model{&model_.vertex_in_camera, &model_.normal_in_camera, model_camera_};
  t0 = Clock::now();
  report_.odometry = odometry::estimate_motion(current_, reference_, &model, guess, options_.odometry, workspace_);
  report_.times.odometry_ms = ms_since(t0);
  Verdict verdict = validate(report_.odometry, options_.odometry.method, static_cast<int>(n), options_.validation);
  if (verdict.ok()) {
    std::swap(current_, reference_);
    accept(frame, orthonormalised(world_from_reference_ * report_.odometry.ref_from_cur * options_.injected_drift), n);
  } else {
    reject(frame, std::move(verdict));
  }
  report_.state = state_;
  return report_;
}

}  // namespace objscan::tracking
