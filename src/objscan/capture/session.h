// A scanning session: what `objscan record` runs, with or without its
// window. One capture thread reads the device and hands each frame, once
// converted, to
//   - the recording in progress (Recorder::push, never blocking; a
//     lock-step device such as a replay at rate 0 waits for queue room
//     instead, as a test wants every frame),
//   - the live tracker (LiveTracker::offer, which skips what it has no time for),
//   - the live view: the paper's colour code (live_view.h) and the centre
//     distance, computed once per camera frame for whoever displays it
//     (colour a device does not register to depth, a replayed raw Kinect v1
//     scan, is registered first, as the tracker does, so that the red lies
//     on what is beyond 2 m).
// Recordings are started and stopped from any thread (the window's Space);
// stopping hands the recorder to the background, where it drains and
// finishes while the next one may already record. A recording can be played
// back in the view (not recorded). Everything the window shows comes from
// status() and latest_view(), so a test can check it without a display.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "objscan/capture/device.h"
#include "objscan/capture/live_tracker.h"
#include "objscan/capture/live_view.h"
#include "objscan/capture/recorder.h"

namespace objscan::capture {

struct SessionOptions {
  RecorderOptions recorder;     // where and how recordings are written
  LiveViewOptions view;         // the colour code (--far)
  LiveTrackerOptions tracker;   // the live tracker's threads and view
  bool live_tracking = true;    // run the live tracker on the frames
  bool live_view = true;        // compute the coded view (a window shows it)
  std::int64_t max_frames = 0;  // a recording stops after this many frames (0: no limit)
  double max_seconds = 0.0;     // ... or this many seconds of device time (0: no limit)
  int read_timeout_ms = 500;    // each wait for a device frame
  // Throws InvalidArgument naming the field (and checks the nested options).
  void check() const;
};

// The coded live view of one camera frame.
struct ViewFrame {
  ImageRgb8 coded;           // the colour feed with the distance code
  std::int64_t number = -1;  // the device frame it shows
  std::int64_t timestamp_us = 0;
  CentreDistance centre;     // of that frame
  bool playback = false;     // a recording played back, not the live device
  std::uint64_t serial = 0;  // increases with every new view
};

struct SessionStatus {
  DeviceInfo device;
  std::int64_t frames_seen = 0;  // frames read from the live device
  double device_fps = 0.0;       // frames per second over the last ~2 s
  bool device_ended = false;     // the device has no more frames (or failed: device_error)
  std::string device_error;
  std::optional<RecorderStats> recording;  // the recording in progress
  int finishing = 0;                       // recordings draining and being zipped in the background
  std::optional<RecorderStats> last;       // the recording finished last
  std::string start_error;                 // why the last start_recording failed (e.g. disk full)
  LiveTrackState tracker;                  // idle when live tracking is off
  CentreDistance centre;                   // of the newest frame
  std::string message;                     // what the operator should do (operator_message)
  bool playing_back = false;
  std::string playback;  // the recording played back
};

class Session {
 public:
  // Starts the capture thread. Throws InvalidArgument for bad options.
  Session(std::unique_ptr<Device> device, SessionOptions options, RecorderHooks hooks = {});
  ~Session();  // stops recording, waits for every recording to finish
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Starts a recording (a new name each time). Returns false and sets
  // status().start_error when it cannot (disk full, not writable, playing back).
  bool start_recording();
  // Stops the recording in progress; it finishes in the background.
  void stop_recording(const std::string& reason = "requested");
  bool toggle_recording();  // true if a recording is now in progress
  bool recording() const;

  // Copies the newest view into `out` if it is newer than out.serial.
  bool latest_view(ViewFrame& out) const;
  SessionStatus status() const;
  // The recordings that finished since the last call.
  std::vector<RecorderStats> take_finished();
  // Waits until no recording is in progress or finishing.
  void wait_idle();

  // Plays a recording (any scan) in the view at its recorded rate; it is
  // not recorded, and the live device is not read meanwhile. Throws as
  // open_device("replay:...") does, and InvalidArgument while recording.
  void play(const std::filesystem::path& scan);
  void stop_playback();

  const DeviceInfo& device() const { return device_->info(); }
  LiveTracker* tracker() { return tracker_.get(); }

 private:
  void capture_loop();
  void handle_frame(const CapturedFrame& frame, const DeviceInfo& from, bool playback);
  void record_frame(const CapturedFrame& frame);
  void update_view(const CapturedFrame& frame, const DeviceInfo& from, bool playback);
  void collect_finished();  // mutex_ held
  void end_playback();      // mutex_ held, capture thread

  SessionOptions options_;
  RecorderHooks hooks_;
  std::unique_ptr<Device> device_;
  std::unique_ptr<LiveTracker> tracker_;

  mutable std::mutex mutex_;
  std::shared_ptr<Recorder> recorder_;                // in progress
  std::vector<std::shared_ptr<Recorder>> finishing_;  // stopped, draining / zipping
  std::vector<RecorderStats> finished_;               // not taken yet
  std::optional<RecorderStats> last_;
  std::string start_error_;
  std::unique_ptr<Device> playback_;  // the capture thread's (changed under mutex_)
  std::string playback_name_;
  std::unique_ptr<Device> requested_playback_;  // play() asks for it
  std::string requested_name_;
  bool stop_playback_requested_ = false;
  ViewFrame view_;          // the newest view
  ImageRgb8 view_scratch_;  // the capture thread's
  ImageF view_depth_m_;     // ... for the colour registration of the view
  ImageRgb8 view_color_;
  CentreDistance centre_;
  std::int64_t frames_seen_ = 0;
  std::vector<double> frame_times_;  // wall seconds of recent frames
  bool device_ended_ = false;
  std::string device_error_;
  std::atomic<bool> quit_{false};
  std::thread capture_;
};

}  // namespace objscan::capture
