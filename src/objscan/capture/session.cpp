#include "objscan/capture/session.h"

#include <chrono>
#include <utility>

#include <fmt/format.h>

#include "objscan/capture/thread_stats.h"
#include "objscan/core/error.h"
#include "objscan/io/depth.h"
#include "objscan/tracking/color_registration.h"

namespace objscan::capture {

namespace fs = std::filesystem;

namespace {

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void SessionOptions::check() const {
  recorder.check();
  view.check();
  tracker.check();
  require(max_frames >= 0 && max_seconds >= 0, "recording limits must not be negative");
  require(read_timeout_ms > 0, "device read timeout {} ms must be positive", read_timeout_ms);
}

Session::Session(std::unique_ptr<Device> device, SessionOptions options, RecorderHooks hooks)
    : options_(std::move(options)), hooks_(std::move(hooks)), device_(std::move(device)) {
  options_.check();
  if (options_.live_tracking) tracker_ = std::make_unique<LiveTracker>(device_->info(), options_.tracker);
  capture_ = std::thread([this] { capture_loop(); });
}

Session::~Session() {
  quit_ = true;
  capture_.join();
  stop_recording("requested");
  wait_idle();
}

bool Session::start_recording() {
  {
    std::lock_guard lock(mutex_);
    if (recorder_) return true;
    if (playback_) {
      start_error_ = "a recording is being played back: stop it first";
      return false;
    }
    if (device_ended_) {
      start_error_ = "the device has no more frames";
      return false;
    }
  }
  std::shared_ptr<Recorder> r;
  try {
    r = std::make_shared<Recorder>(device_->info(), options_.recorder, hooks_);
  } catch (const Error& e) {
    std::lock_guard lock(mutex_);
    start_error_ = e.what();
    return false;
  }
  if (tracker_) tracker_->reset();  // the model of this scan
  std::lock_guard lock(mutex_);
  start_error_.clear();
  recorder_ = std::move(r);
  return true;
}

void Session::stop_recording(const std::string& reason) {
  std::lock_guard lock(mutex_);
  if (!recorder_) return;
  recorder_->stop(reason);
  finishing_.push_back(std::move(recorder_));
  recorder_.reset();
}

bool Session::toggle_recording() {
  if (recording()) {
    stop_recording();
    return false;
  }
  return start_recording();
}

bool Session::recording() const {
  std::lock_guard lock(mutex_);
  return recorder_ != nullptr;
}

void Session::collect_finished() {
  for (auto it = finishing_.begin(); it != finishing_.end();) {
    if (!(*it)->finished()) {
      ++it;
      continue;
    }
    const RecorderStats s = (*it)->stats();
    finished_.push_back(s);
    last_ = s;
    it = finishing_.erase(it);  // its threads have ended: destruction joins at once
  }
}

bool Session::latest_view(ViewFrame& out) const {
  std::lock_guard lock(mutex_);
  if (view_.serial == out.serial) return false;
  out = view_;
  return true;
}

SessionStatus Session::status() const {
  SessionStatus s;
  s.device = device_->info();
  if (tracker_) s.tracker = tracker_->state();
  std::lock_guard lock(mutex_);
  const_cast<Session*>(this)->collect_finished();
  s.frames_seen = frames_seen_;
  if (frame_times_.size() > 1) s.device_fps = (frame_times_.size() - 1) / (frame_times_.back() - frame_times_.front());
  s.device_ended = device_ended_;
  s.device_error = device_error_;
  if (recorder_) s.recording = recorder_->stats();
  s.finishing = static_cast<int>(finishing_.size());
  s.last = last_;
  s.start_error = start_error_;
  s.centre = centre_;
  s.message = operator_message(s.tracker, centre_, options_.view);
  s.playing_back = playback_ != nullptr;
  s.playback = playback_name_;
  return s;
}

std::vector<RecorderStats> Session::take_finished() {
  std::lock_guard lock(mutex_);
  collect_finished();
  return std::exchange(finished_, {});
}

void Session::wait_idle() {
  for (;;) {
    std::shared_ptr<Recorder> r;
    {
      std::lock_guard lock(mutex_);
      collect_finished();
      if (!recorder_ && finishing_.empty()) return;
      r = finishing_.empty() ? nullptr : finishing_.front();
    }
    if (r)
      r->wait();
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void Session::play(const fs::path& scan) {
  // The live device is not read while a recording plays: a recording in
  // progress would lose those frames.
  require(!recording(), "a recording is in progress: stop it (Space) before playing one back");
  DeviceOptions o;
  o.rate = 1.0;
  auto d = open_device("replay:" + scan.string(), o);
  std::lock_guard lock(mutex_);
  requested_playback_ = std::move(d);
  requested_name_ = scan.filename().string();
}

void Session::stop_playback() {
  std::lock_guard lock(mutex_);
  requested_playback_.reset();
  stop_playback_requested_ = true;
}

void Session::end_playback() {
  playback_.reset();
  playback_name_.clear();
}

void Session::capture_loop() {
  const ThreadAccount account("capture");
  CapturedFrame frame;
  while (!quit_) {
    // Only this thread replaces playback_ (as play() and stop_playback() ask).
    std::unique_lock lock(mutex_);
    if (stop_playback_requested_) end_playback();
    stop_playback_requested_ = false;
    if (requested_playback_) {
      playback_ = std::move(requested_playback_);
      playback_name_ = std::move(requested_name_);
    }
    Device* d = playback_ ? playback_.get() : device_.get();
    const bool playback = playback_ != nullptr;
    lock.unlock();
    ReadStatus st = ReadStatus::kTimeout;
    try {
      st = d->read(frame, options_.read_timeout_ms);
    } catch (const Error& e) {
      lock.lock();
      if (playback) {
        end_playback();
        continue;
      }
      device_error_ = e.what();
      device_ended_ = true;
      lock.unlock();
      stop_recording("device failed");
      return;
    }
    if (st == ReadStatus::kTimeout) continue;
    if (st == ReadStatus::kEnd) {
      if (playback) {
        std::lock_guard g(mutex_);
        end_playback();
        continue;
      }
      {
        std::lock_guard g(mutex_);
        device_ended_ = true;
      }
      stop_recording("device ended");
      return;
    }
    handle_frame(frame, d->info(), playback);
  }
}

void Session::handle_frame(const CapturedFrame& frame, const DeviceInfo& from, bool playback) {
  if (!playback) {
    record_frame(frame);
    if (tracker_) tracker_->offer(frame);
  }
  update_view(frame, from, playback);
}

void Session::record_frame(const CapturedFrame& frame) {
  std::shared_ptr<Recorder> r;
  {
    std::lock_guard lock(mutex_);
    ++frames_seen_;
    frame_times_.push_back(wall_seconds());
    while (frame_times_.size() > 2 && frame_times_.back() - frame_times_.front() > 2.0)
      frame_times_.erase(frame_times_.begin());
    r = recorder_;
  }
  if (!r) return;
  // A lock-step device (a replay at rate 0) waits for the encoders: every frame recorded.
  if (device_->info().lock_step)
    while (!r->queue_has_room() && !r->stopping()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  r->push(frame);
  const RecorderStats s = r->stats();
  if (r->stopping()) {  // it stopped itself: disk full, a write failed
    std::lock_guard lock(mutex_);
    if (recorder_ == r) {
      finishing_.push_back(std::move(recorder_));
      recorder_.reset();
    }
  } else if (options_.max_frames > 0 && s.frames_pushed >= options_.max_frames) {
    stop_recording("frames");
  } else if (options_.max_seconds > 0 && s.elapsed_s + 1.0 / device_->info().fps >= options_.max_seconds) {
    stop_recording("seconds");
  }
}

void Session::update_view(const CapturedFrame& frame, const DeviceInfo& from, bool playback) {
  const CentreDistance centre = centre_distance(frame.depth_mm);
  if (options_.live_view && from.color_registered) {
    render_live_view(frame, options_.view, view_scratch_);
  } else if (options_.live_view) {
    static const io::DepthDecoding kMillimetres{};
    io::depth_raw_to_m(frame.depth_mm, kMillimetres, view_depth_m_);
    tracking::register_color(view_depth_m_, frame.color, from.camera, tracking::color_registration_for("auto", false),
                             view_color_);
    render_live_view(view_color_, frame.depth_mm, options_.view, view_scratch_);
  }
  std::lock_guard lock(mutex_);
  centre_ = centre;
  if (!options_.live_view) return;
  std::swap(view_.coded, view_scratch_);
  view_.number = frame.number;
  view_.timestamp_us = frame.timestamp_us;
  view_.centre = centre;
  view_.playback = playback;
  ++view_.serial;
}

}  // namespace objscan::capture
