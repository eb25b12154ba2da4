#include "objscan/tracking/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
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
  require(std::isfinite(recovery_s) && recovery_s >= 0.0, "tracker recovery_s must be >= 0, got {}", recovery_s);
  require(resume_frames >= 1, "tracker resume_frames must be >= 1, got {}", resume_frames);
  require(keyframes_per_attempt >= 0, "tracker keyframes_per_attempt must be >= 0, got {}", keyframes_per_attempt);
  require(std::isfinite(relocalise_interval_s) && relocalise_interval_s >= 0.0,
          "tracker relocalise_interval_s must be >= 0, got {}", relocalise_interval_s);
  require(std::isfinite(frame_rate_hz) && frame_rate_hz >= 0.0, "tracker frame_rate_hz must be >= 0, got {}",
          frame_rate_hz);
  require(std::isfinite(min_valid_depth) && min_valid_depth >= 0.0 && min_valid_depth < 1.0,
          "tracker min_valid_depth must be in [0, 1), got {}", min_valid_depth);
  require(injected_drift.matrix().allFinite() &&
              (injected_drift.linear() - project_to_so3(injected_drift.linear())).norm() < 1e-6,
          "tracker injected_drift must be a rigid transform");
}

Tracker::Tracker(const PinholeCamera& camera, const TrackerOptions& options)
    : camera_(camera),
      options_(options),
      volume_((options.check(), options.tsdf)) {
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
  if (recovery_) {
    Recovery& rc = *recovery_;
    if (rc.held++ == 0) rc.resumed_s = seconds_between(options_, rc.start_index, rc.start_time_s, frame.index,
                                                       frame.timestamp_s);
    if (report_.relocalised) relocalised_in_recovery_ = true;
    if (rc.held >= options_.resume_frames) {
      Gap g{rc.first.frame_index, rc.last_failed_index, rc.failed, rc.resumed_s, rc.first.reason, rc.first.detail,
            relocalised_in_recovery_};
      gaps_.push_back(g);
      report_.gap_closed = std::move(g);
      recovery_.reset();
      relocalised_in_recovery_ = false;
    }
  }
  last_relocalisation_s_.reset();
  relocalisation_round_ = 0;
  if (initialised_) history_.add(report_.odometry, seconds_since_reference(frame));
  if (keyframes_.empty() || pose_distance(keyframes_.back(), world_from_camera) >= 1.0) keyframes_.push_back(world_from_camera);
  world_from_reference_ = world_from_camera;
  reference_index_ = frame.index;
  reference_time_s_ = frame.timestamp_s;
  state_ = recovery_ ? TrackState::kRecovering : TrackState::kTracking;
  report_.accepted = true;
  report_.world_from_camera = world_from_camera;
  trajectory_.push_back({frame.timestamp_s, frame.index, world_from_camera});
}

void Tracker::reject(const RgbdFrame& frame, Verdict verdict) {
  if (!recovery_) {
    Recovery rc;
    rc.first = LossInfo{frame.index, verdict.reason, verdict.detail};
    rc.start_index = initialised_ ? reference_index_ : first_offered_index_;
    rc.start_time_s = initialised_ ? reference_time_s_ : first_offered_time_s_;
    recovery_ = rc;
  }
  Recovery& rc = *recovery_;
  ++rc.failed;
  rc.held = 0;
  rc.last_failed_index = frame.index;
  rc.last_failed_s = seconds_between(options_, rc.start_index, rc.start_time_s, frame.index, frame.timestamp_s);
  report_.verdict = std::move(verdict);
  const bool too_many = options_.recovery_frames > 0 && rc.failed > static_cast<std::size_t>(options_.recovery_frames);
  const bool too_long = rc.last_failed_s > options_.recovery_s;
  state_ = too_many || too_long ? TrackState::kLost : TrackState::kRecovering;
  if (state_ == TrackState::kLost) loss_ = rc.first;
}

bool Tracker::try_model_at(const Pose& world_from_model, double elapsed_s, Verdict& verdict) {
  // The model raycast where the camera may be (rays searched near the
  // frame's own depth: a wrong pose finds little), aligned to with the
  // tracker's own objective: ICP against that model, photometric against
  // the last good frame.
  volume_.raycast_near(model_camera_, world_from_model, pre_.depth_m, camera_, candidate_model_, raycast_options_);
  odometry::ModelMaps model{&candidate_model_.vertex_in_camera, &candidate_model_.normal_in_camera, model_camera_};
  model.model_from_ref = world_from_model.inverse() * world_from_reference_;
  const Pose guess = orthonormalised(world_from_reference_.inverse() * world_from_model);
  odometry::OdometryResult r =
      odometry::estimate_motion(current_, reference_, &model, guess, options_.odometry, workspace_);
  ++report_.attempts;
  Verdict v = validate(r, options_.odometry.method, elapsed_s, options_.validation, &history_);
  if (!v.ok()) {
    if (verdict.ok()) verdict = std::move(v);
    return false;
  }
  report_.odometry = std::move(r);
  return true;
}

std::vector<Pose> Tracker::recovery_candidates(const Pose& guess, double elapsed_s, bool& searched) {
  // Where the camera would be had it kept its motion (after a gap, the
  // model seen from there overlaps the frame; seen from the last good pose
  // it may not), then, at most every relocalise_interval_s, the search: the
  // model seen from keyframe poses, nearest the last good one first, a
  // window of keyframes_per_attempt moving outwards from attempt to attempt
  // (the camera came back to where it was: KinectFusion-style relocalisation
  // against the model, Glocker et al. 2013 pick the keyframe by appearance).
  std::vector<Pose> out{orthonormalised(world_from_reference_ * guess)};
  searched = options_.relocalise && !keyframes_.empty() &&
             (!last_relocalisation_s_ || elapsed_s - *last_relocalisation_s_ >= options_.relocalise_interval_s);
  if (!searched) return out;
  last_relocalisation_s_ = elapsed_s;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t k = 0; k < keyframes_.size(); ++k)
    near.emplace_back(pose_distance(keyframes_[k], world_from_reference_), k);
  std::sort(near.begin(), near.end());
  const std::size_t per = std::min(static_cast<std::size_t>(options_.keyframes_per_attempt), near.size());
  const std::size_t first = (relocalisation_round_++ * per) % near.size();
  for (std::size_t i = 0; i < per; ++i) out.push_back(keyframes_[near[(first + i) % near.size()].second]);
  return out;
}

bool Tracker::recover(const RgbdFrame& frame, const Pose& guess, double elapsed_s, Verdict& verdict) {
  bool searched = false;
  const std::vector<Pose> candidates = recovery_candidates(guess, elapsed_s, searched);
  report_.relocalisation_tried = searched;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    Verdict v;
    if (!try_model_at(candidates[k], elapsed_s, v)) continue;
    report_.relocalised = k > 0;
    std::swap(current_, reference_);
    const Pose world_from_camera = orthonormalised(world_from_reference_ * report_.odometry.ref_from_cur);
    accept(frame, world_from_camera, std::max<std::int64_t>(1, frame.index - reference_index_));
    if (report_.relocalised) velocity_ = Pose::Identity();  // the motion through the gap is unknown
    return true;
  }
  if (searched) verdict.detail += "; relocalisation found no pose that holds";
  return false;
}

std::optional<Gap> Tracker::open_gap() const {
  if (!recovery_) return std::nullopt;
  const Recovery& rc = *recovery_;
  return Gap{rc.first.frame_index, rc.last_failed_index, rc.failed, rc.last_failed_s, rc.first.reason, rc.first.detail,
             relocalised_in_recovery_};
}

double seconds_between(const TrackerOptions& o, std::int64_t index_a, double time_a_s, std::int64_t index_b,
                       double time_b_s) {
  if (o.frame_rate_hz > 0.0) return static_cast<double>(index_b - index_a) / o.frame_rate_hz;
  if (time_b_s > time_a_s || index_b == index_a) return time_b_s - time_a_s;
  return static_cast<double>(index_b - index_a) / kAssumedFrameRateHz;  // frames without capture times
}

const Pose& Tracker::mean_velocity() {
  constexpr std::size_t kSpan = 10;  // accepted frames, ~1/3 s at 30 Hz
  const std::size_t m = trajectory_.size();
  if (m < 3) return velocity_;
  const StampedPose& a = trajectory_[m - std::min(m, kSpan + 1)];
  const StampedPose& b = trajectory_.back();
  const std::int64_t d = b.index - a.index;
  if (d <= 0) return velocity_;
  mean_velocity_ = orthonormalised(se3_exp(se3_log(a.world_from_camera.inverse() * b.world_from_camera) / double(d)));
  return mean_velocity_;
}

double pose_distance(const Pose& a, const Pose& b) {
  // 10 cm or 10 degrees count as one.
  return translation_distance(a, b) / 0.1 + rotation_distance(a, b) * 180.0 / std::numbers::pi / 10.0;
}

double Tracker::seconds_since_reference(const RgbdFrame& frame) const {
  return seconds_between(options_, reference_index_, reference_time_s_, frame.index, frame.timestamp_s);
}

Verdict Tracker::estimate(const Pose& velocity_guess, double elapsed_s) {
  const odometry::ModelMaps model{&model_.vertex_in_camera, &model_.normal_in_camera, model_camera_};
  // The constant-velocity guess, then (a wider basin where the motion
  // changed: a stop, a turn, the end of a gap) no motion.
  const Pose guesses[] = {velocity_guess, Pose::Identity()};
  const int n_guesses = velocity_guess.isApprox(Pose::Identity()) ? 1 : 2;
  Verdict first;
  odometry::OdometryResult first_result;
  for (int k = 0; k < n_guesses; ++k) {
    report_.odometry = odometry::estimate_motion(current_, reference_, &model, guesses[k], options_.odometry, workspace_);
    ++report_.attempts;
    Verdict v = validate(report_.odometry, options_.odometry.method, elapsed_s, options_.validation, &history_);
    if (v.ok()) return v;
    if (k == 0) {
      first = std::move(v);
      first_result = report_.odometry;
    }
  }
  report_.odometry = first_result;  // report why the natural guess failed
  return first;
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
    if (!recovery_) {  // time runs from the first frame offered
      first_offered_index_ = frame.index;
      first_offered_time_s_ = frame.timestamp_s;
    }
    if (!initialise(frame)) reject(frame, {LossReason::kNoDepth, "no frame to start from"});
    report_.state = state_;
    return report_;
  }
  const double elapsed_s = seconds_since_reference(frame);
  const double valid = valid_depth_fraction(pre_.depth_m);
  if (valid < options_.min_valid_depth) {
    reject(frame, {LossReason::kNoDepth, fmt::format("{:.1f}% valid depth", 100.0 * valid)});
    report_.state = state_;
    return report_;
  }
  // Constant velocity (the last step) over the frames since the reference;
  // across a gap, the mean step of the last frames (the last one's hand
  // jitter, extrapolated over many frames, would put the guess far off).
  const std::int64_t n = std::max<std::int64_t>(1, frame.index - reference_index_);
  const Pose& velocity = recovery_ && initialised_ ? mean_velocity() : velocity_;
  const Pose guess = options_.constant_velocity ? extrapolate(velocity, n) : Pose::Identity();
  t0 = Clock::now();
  Verdict verdict = estimate(guess, elapsed_s);
  report_.times.odometry_ms = ms_since(t0);
  if (verdict.ok()) {
    std::swap(current_, reference_);
    accept(frame, orthonormalised(world_from_reference_ * report_.odometry.ref_from_cur * options_.injected_drift), n);
  } else if (!recover(frame, guess, elapsed_s, verdict)) {
    reject(frame, std::move(verdict));
  }
  report_.state = state_;
  return report_;
}

}  // namespace objscan::tracking
