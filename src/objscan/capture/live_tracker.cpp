#include "objscan/capture/live_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include "objscan/capture/thread_stats.h"
#include "objscan/core/error.h"
#include "objscan/tracking/color_registration.h"
#include "objscan/tracking/tracker.h"

namespace objscan::capture {

namespace {

using Clock = std::chrono::steady_clock;

tracking::TrackerOptions tracker_options(const DeviceInfo& device) {
  tracking::TrackerOptions o;
  // As `objscan reconstruct --color-camera auto`: raw Kinect v1 colour is
  // registered to depth, registered colour is used as it is.
  o.preprocess.color_registration = tracking::color_registration_for("auto", device.color_registered);
  return o;
}

PinholeCamera scaled(const PinholeCamera& c, int width) {
  const double s = static_cast<double>(width) / c.width;
  PinholeCamera out;
  out.width = width;
  out.height = std::max(1, static_cast<int>(std::lround(c.height * s)));
  out.fx = c.fx * s;
  out.fy = c.fy * s;
  out.cx = (c.cx + 0.5) * s - 0.5;
  out.cy = (c.cy + 0.5) * s - 0.5;
  return out;
}

// The model's colour, lit by a light at the camera (|n . z|), on dark grey.
void shade(const tsdf::RaycastMaps& maps, ImageRgb8& out) {
  out.resize(maps.depth_m.width(), maps.depth_m.height());
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) {
      if (maps.depth_m(x, y) <= 0.0f) {
        out(x, y) = Rgb8{40, 40, 46};
        continue;
      }
      const float light = 0.35f + 0.65f * std::abs(maps.normal_in_camera(x, y).z());
      const Rgb8 c = maps.color.empty() ? Rgb8{200, 200, 200} : maps.color(x, y);
      out(x, y) = Rgb8{static_cast<std::uint8_t>(c.r * light), static_cast<std::uint8_t>(c.g * light),
                       static_cast<std::uint8_t>(c.b * light)};
    }
}

std::string message_for(const tracking::FrameReport& r, double since_found_s, double found_again_s) {
  switch (r.state) {
    case tracking::TrackState::kLost:
      return "tracking lost: starting a new model";
    case tracking::TrackState::kRecovering:
      return r.verdict.reason == tracking::LossReason::kImpossibleMotion ? "moving too fast: go back to where it was"
                                                                         : "tracking lost: go back to where it was";
    case tracking::TrackState::kTracking:
      break;
  }
  return since_found_s < found_again_s ? "found again" : "";
}

}  // namespace

void LiveTrackerOptions::check() const {
  require(threads >= 1, "live tracker threads {} must be at least 1", threads);
  require(view_width >= 16 && view_width <= 1024, "model view width {} must be in [16, 1024]", view_width);
  require(view_interval_s > 0 && restart_after_lost_s >= 0 && found_again_s >= 0,
          "live tracker intervals must not be negative");
}

struct LiveTracker::Impl {
  Impl(const DeviceInfo& d, const LiveTrackerOptions& o)
      : device(d), options(o), arena(o.threads), view_camera(scaled(d.camera, o.view_width)) {
    options.check();
    worker = std::thread([this] { loop(); });
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      quit = true;
    }
    cv.notify_all();
    worker.join();
  }

  void loop() {
    const ThreadAccount account("tracker");
    CapturedFrame frame;
    RgbdFrame rgbd;
    for (;;) {
      {
        std::unique_lock lock(mutex);
        cv.wait(lock, [&] { return quit || has_pending; });
        if (quit) return;
        std::swap(frame, pending);
        has_pending = false;
        if (reset_requested) {
          tracker.reset();
          reset_requested = false;
        }
      }
      to_rgbd(frame, rgbd);
      arena.execute([&] { track(rgbd); });
    }
  }

  // One frame through the tracker (in the arena), then the state and view.
  void track(const RgbdFrame& rgbd) {
    if (!tracker) tracker = std::make_unique<tracking::Tracker>(device.camera, tracker_options(device));
    const tracking::FrameReport& r = tracker->track(rgbd);
    const double t = rgbd.timestamp_s;
    if (r.gap_closed || r.relocalised) found_at_s = t;
    if (r.accepted) last_pose = r.world_from_camera;
    const bool render = r.accepted && (!last_view_s || t - *last_view_s >= options.view_interval_s || t < *last_view_s);
    if (render) {
      tracker->volume().raycast(view_camera, last_pose, maps);
      shade(maps, view_scratch);
      last_view_s = t;
    }
    const auto now = Clock::now();
    std::lock_guard lock(mutex);
    times.push_back(now);
    while (!times.empty() && now - times.front() > std::chrono::seconds(2)) times.pop_front();
    s.fps = times.size() > 1 ? (times.size() - 1) / std::chrono::duration<double>(times.back() - times.front()).count()
                             : 0.0;
    ++s.tracked;
    if (r.accepted) ++s.accepted;
    s.last_frame = r.index;
    s.state = tracking::to_string(r.state);
    s.reason =
        r.accepted ? std::string() : fmt::format("{}: {}", tracking::to_string(r.verdict.reason), r.verdict.detail);
    s.message = message_for(r, found_at_s ? t - *found_at_s : 1e9, options.found_again_s);
    if (render) {
      std::swap(view, view_scratch);
      ++view_serial;
    }
    if (r.state == tracking::TrackState::kLost) {
      if (!lost_at_s) lost_at_s = t;
      if (t - *lost_at_s >= options.restart_after_lost_s) {  // start afresh: a new model from the next frame
        tracker.reset();
        lost_at_s.reset();
        last_view_s.reset();
        ++s.restarts;
      }
    } else {
      lost_at_s.reset();
    }
  }

  DeviceInfo device;
  LiveTrackerOptions options;
  tbb::task_arena arena;
  PinholeCamera view_camera;
  std::unique_ptr<tracking::Tracker> tracker;  // the tracker thread's
  tsdf::RaycastMaps maps;
  ImageRgb8 view_scratch;
  Pose last_pose = Pose::Identity();
  std::optional<double> last_view_s, found_at_s, lost_at_s;

  mutable std::mutex mutex;
  std::condition_variable cv;
  CapturedFrame pending;
  bool has_pending = false;
  bool reset_requested = false;
  bool quit = false;
  LiveTrackState s;
  std::deque<Clock::time_point> times;
  ImageRgb8 view;
  std::uint64_t view_serial = 0;
  std::thread worker;
};

LiveTracker::LiveTracker(const DeviceInfo& device, const LiveTrackerOptions& options)
    : impl_(std::make_unique<Impl>(device, options)) {}

LiveTracker::~LiveTracker() = default;

void LiveTracker::offer(const CapturedFrame& frame) {
  {
    std::lock_guard lock(impl_->mutex);
    ++impl_->s.offered;
    if (impl_->has_pending) ++impl_->s.skipped;
    impl_->pending.color = frame.color;
    impl_->pending.depth_mm = frame.depth_mm;
    impl_->pending.number = frame.number;
    impl_->pending.timestamp_us = frame.timestamp_us;
    impl_->has_pending = true;
  }
  impl_->cv.notify_one();
}

void LiveTracker::reset() {
  std::lock_guard lock(impl_->mutex);
  impl_->reset_requested = true;
}

LiveTrackState LiveTracker::state() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->s;
}

bool LiveTracker::model_view(ImageRgb8& out, std::uint64_t& serial) const {
  std::lock_guard lock(impl_->mutex);
  if (impl_->view_serial == serial) return false;
  out = impl_->view;
  serial = impl_->view_serial;
  return true;
}

std::string operator_message(const LiveTrackState& tracker, const CentreDistance& centre, const LiveViewOptions& view,
                             double too_close_m) {
  if (!tracker.message.empty()) return tracker.message;
  if (!centre.median_m) return "no depth at the centre";
  if (*centre.median_m < too_close_m) return "too close";
  if (*centre.median_m > view.far_m) return "too far";
  return "";
}

}  // namespace objscan::capture
