// Live tracking feedback while scanning (beyond the paper, as InfiniTAM or
// Structure-style scanners do): the fast tracker (tracking::Tracker, the
// frame-to-model tracker of `objscan reconstruct`) runs on the live frames in
// its own thread, on at most `threads` cores, and takes the newest frame
// whenever it is free (frames it had no time for are skipped and counted),
// so it never slows the capture or the recording, and a recording never
// depends on it. It says what state it is in, why a frame was rejected,
// what the operator should do, and renders a small view of the model so
// far.
//
// Raw Kinect v1 colour (a replayed 7-Scenes scan, DeviceInfo::
// color_registered false) is registered to depth as `objscan reconstruct`
// does (tracking::color_registration_for("auto", ...)).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "objscan/capture/device.h"
#include "objscan/capture/live_view.h"
#include "objscan/core/image.h"

namespace objscan::capture {

struct LiveTrackerOptions {
  int threads = 1;                    // cores the tracker's parallel loops may use (its own TBB arena)
  int view_width = 160;               // width of the model view (height in the camera's aspect)
  double view_interval_s = 0.5;       // the model view is rendered at most this often
  double restart_after_lost_s = 2.0;  // seconds (device time) after a loss until a new model starts
  double found_again_s = 1.5;         // "found again" is shown this long after tracking resumes
  // Throws InvalidArgument naming the field.
  void check() const;
};

struct LiveTrackState {
  std::string state = "idle";    // idle (no frame yet), tracking, recovering, lost
  std::string reason;            // why the last rejected frame failed (tracking::LossReason), with detail
  std::string message;           // for the operator: "moving too fast: go back to where it was", ...
  std::int64_t offered = 0;      // frames offered
  std::int64_t tracked = 0;      // frames the tracker ran on
  std::int64_t skipped = 0;      // frames it had no time for
  std::int64_t accepted = 0;     // frames whose pose held (fused into the model)
  std::int64_t last_frame = -1;  // the last frame it ran on
  double fps = 0.0;              // frames tracked per second, over the last ~2 s
  int restarts = 0;              // models started afresh after a loss
};

class LiveTracker {
 public:
  explicit LiveTracker(const DeviceInfo& device, const LiveTrackerOptions& options = {});
  ~LiveTracker();
  LiveTracker(const LiveTracker&) = delete;
  LiveTracker& operator=(const LiveTracker&) = delete;

  // Hands the tracker a frame: it replaces a frame still waiting (a skip);
  // the tracker takes the newest when free. Copies; never waits for tracking.
  void offer(const CapturedFrame& frame);
  // Starts a new model with the next frame (a new scan).
  void reset();
  LiveTrackState state() const;
  // The model view (shaded, coloured raycast at the last good pose), if it
  // changed since `serial` (updated): true and `out` filled.
  bool model_view(ImageRgb8& out, std::uint64_t& serial) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The message for the operator: the tracker's, else the centre distance
// (too close below too_close_m, too far beyond view.far_m, no depth).
std::string operator_message(const LiveTrackState& tracker, const CentreDistance& centre, const LiveViewOptions& view,
                             double too_close_m = 0.5);

}  // namespace objscan::capture
