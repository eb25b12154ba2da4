#include "objscan/capture/recorder.h"

#include <cmath>
#include <ctime>

#include <fmt/format.h>

#include "objscan/capture/thread_stats.h"
#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/redwood_format.h"

namespace objscan::capture {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string utc_now(double& unix_s) {
  const auto now = std::chrono::system_clock::now();
  unix_s = std::chrono::duration<double>(now.time_since_epoch()).count();
  return utc_time_text(std::chrono::system_clock::to_time_t(now));
}

std::string_view as_chars(const std::vector<std::uint8_t>& b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

}  // namespace

void RecorderOptions::check() const {
  require(layout == "zip" || layout == "folder", "recording layout \"{}\" must be zip or folder", layout);
  require(queue_frames >= 1 && queue_frames <= 10000, "recorder queue of {} frames must be in [1, 10000]",
          queue_frames);
  require(encoders >= 1 && encoders <= 64, "recorder encoders {} must be in [1, 64]", encoders);
  require(jpeg_quality >= 1 && jpeg_quality <= 100, "JPEG quality {} must be in [1, 100]", jpeg_quality);
  require(png_level >= 0 && png_level <= 9, "PNG level {} must be in [0, 9]", png_level);
  require(sidecar_interval_s > 0 && monitor_interval_s > 0, "recorder intervals must be positive");
  require(name.empty() || valid_recording_name(name),
          "recording name \"{}\": use letters, digits, '-', '_' and '.', not ending in .partial", name);
}

Recorder::Recorder(const DeviceInfo& device, RecorderOptions options, RecorderHooks hooks)
    : options_(std::move(options)), hooks_(std::move(hooks)) {
  options_.check();
  if (!hooks_.write_file) hooks_.write_file = write_whole_file;
  if (!hooks_.free_bytes) hooks_.free_bytes = [](const fs::path& p) { return free_bytes(p); };
  std::error_code ec;
  fs::create_directories(options_.folder, ec);
  if (ec) throw_for_file<IoError>(options_.folder.string(), "cannot create the recordings folder: {}", ec.message());
  const std::uint64_t free = hooks_.free_bytes(options_.folder);
  if (free < options_.min_free_bytes)
    throw_for_file<IoError>(options_.folder.string(), "only {} MB free; recording needs more than {} MB", free >> 20,
                            options_.min_free_bytes >> 20);
  const std::string base = options_.name.empty() ? timestamped_name() : options_.name;
  for (int attempt = 0;; ++attempt) {  // another recorder may take the same name at the same moment
    sidecar_.name = unique_recording_name(options_.folder, base);
    try {
      lock_.emplace(create_partial(options_.folder, sidecar_.name));
      break;
    } catch (const InvalidArgument&) {
      if (attempt >= 10) throw;
    }
  }
  partial_ = partial_path(options_.folder, sidecar_.name);
  sidecar_.layout = options_.layout;
  sidecar_.device = device;
  sidecar_.start_time = utc_now(sidecar_.start_unix_s);
  sidecar_.jpeg_quality = options_.jpeg_quality;
  sidecar_.png_level = options_.png_level;
  sidecar_.encoders = options_.encoders;
  sidecar_.app = options_.app;
  if (!(device.camera == PinholeCamera::primesense()))
    io::write_open3d_intrinsics(options_.folder / (sidecar_.name + std::string(io::kRedwoodIntrinsicsSuffix)),
                                device.camera);
  write_sidecar(sidecar_path(options_.folder, sidecar_.name), sidecar_, hooks_.write_file);
  stats_.name = sidecar_.name;
  stats_.folder = options_.folder;
  stats_.queue_capacity = options_.queue_frames;
  stats_.free_bytes = free;
  slots_.resize(options_.queue_frames);
  for (std::size_t i = options_.queue_frames; i-- > 0;) free_.push_back(i);
  for (int i = 0; i < options_.encoders; ++i) encoders_.emplace_back([this, i] { encode_loop(i); });
  monitor_ = std::thread([this] { monitor_loop(); });
}

Recorder::~Recorder() {
  stop();
  if (monitor_.joinable()) monitor_.join();
}

bool Recorder::push(const CapturedFrame& f) {
  std::size_t slot = 0;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    if (last_number_ && f.number <= *last_number_) {  // the device went back: not a frame of this recording
      ++stats_.dropped_device;
      return false;
    }
    if (last_number_) stats_.dropped_device += f.number - *last_number_ - 1;
    last_number_ = f.number;
    if (free_.empty()) {
      ++stats_.dropped_queue;
      return false;
    }
    slot = free_.back();
    free_.pop_back();
    ++pending_;
    if (stats_.frames_pushed++ == 0) first_timestamp_us_ = f.timestamp_us;
    last_timestamp_us_ = f.timestamp_us;
  }
  slots_[slot].frame.color = f.color;  // the slot is this thread's until it is queued
  slots_[slot].frame.depth_mm = f.depth_mm;
  slots_[slot].frame.number = f.number;
  slots_[slot].frame.timestamp_us = f.timestamp_us;
  bool stopping = false;
  {
    std::lock_guard lock(mutex_);
    --pending_;
    ready_.push_back(slot);
    stopping = stopping_;
  }
  // stop() may have come while the frame was copied: then every encoder must
  // see that nothing is pending any more, not only the one that takes it.
  if (stopping)
    ready_cv_.notify_all();
  else
    ready_cv_.notify_one();
  return true;
}

void Recorder::stop(const std::string& reason, const std::string& detail) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stats_.stop_reason = reason;
    stats_.stop_detail = detail;
    stopping_ = true;
  }
  ready_cv_.notify_all();
}

bool Recorder::queue_has_room() const {
  std::lock_guard lock(mutex_);
  return !free_.empty();
}

bool Recorder::drained() const { return stopping_ && ready_.empty() && pending_ == 0 && busy_encoders_ == 0; }

void Recorder::encode_loop(int index) {
  const ThreadAccount account(fmt::format("rec-encode-{}", index));
  std::vector<std::uint8_t> color, depth;
  for (;;) {
    std::size_t slot = 0;
    bool write = false;
    {
      std::unique_lock lock(mutex_);
      ready_cv_.wait(lock, [&] { return !ready_.empty() || (stopping_ && pending_ == 0); });
      if (ready_.empty()) {
        lock.unlock();
        ready_cv_.notify_all();  // the others see it too
        return;
      }
      slot = ready_.front();
      ready_.pop_front();
      ++busy_encoders_;
      write = !write_failed_;
    }
    std::string failure;
    if (write) {
      try {
        write_frame(slots_[slot].frame, color, depth);
      } catch (const Error& e) {
        failure = e.what();
      }
    }
    {
      std::lock_guard lock(mutex_);
      free_.push_back(slot);
      --busy_encoders_;
      if (write && failure.empty()) {
        if (stats_.frames_written++ == 0) first_write_ = Clock::now();
        stats_.bytes_written += color.size() + depth.size();
      }
      if (!failure.empty()) write_failed_ = true;
    }
    if (!failure.empty()) stop("write failed", failure);
  }
}

void Recorder::write_frame(const CapturedFrame& f, std::vector<std::uint8_t>& color, std::vector<std::uint8_t>& depth) {
  const std::string base = io::redwood_name(f.number, f.timestamp_us, "");
  // No PNG row filter: on real depth both smaller and faster (io's RedwoodWriter).
  io::encode_png_u16(f.depth_mm, depth, {options_.png_level, false});
  hooks_.write_file(partial_ / "depth" / (base + ".png"), as_chars(depth));
  io::encode_jpeg(f.color, color, {options_.jpeg_quality, true});
  hooks_.write_file(partial_ / "rgb" / (base + ".jpg"), as_chars(color));
}

void Recorder::write_progress_sidecar() {
  RecordingSidecar s;
  {
    std::lock_guard lock(mutex_);
    if (stats_.frames_written == sidecar_frames_) return;
    sidecar_frames_ = stats_.frames_written;
    s = sidecar_;
    s.frames = stats_.frames_written;
    s.first_timestamp_us = first_timestamp_us_;
    s.last_timestamp_us = last_timestamp_us_;
    s.dropped_device = stats_.dropped_device;
    s.dropped_queue = stats_.dropped_queue;
    s.bytes = stats_.bytes_written;
  }
  write_sidecar(sidecar_path(options_.folder, s.name), s, hooks_.write_file);
}

void Recorder::monitor_loop() {
  const ThreadAccount account("rec-monitor");
  auto next_sidecar = Clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      finished_cv_.wait_for(lock, std::chrono::duration<double>(options_.monitor_interval_s));
      if (drained()) break;
    }
    try {
      const std::uint64_t free = hooks_.free_bytes(options_.folder);
      std::lock_guard lock(mutex_);
      stats_.free_bytes = free;
      const double seconds = std::chrono::duration<double>(Clock::now() - first_write_).count();
      if (stats_.frames_written > 1 && seconds > 0.25 && free > options_.min_free_bytes)
        stats_.minutes_left = static_cast<double>(free - options_.min_free_bytes) /
                              (static_cast<double>(stats_.bytes_written) / seconds) / 60.0;
    } catch (const Error&) {
      // Free space unknown this time: the next check, or a failing write, will tell.
    }
    const std::uint64_t free = stats().free_bytes;
    if (free < options_.min_free_bytes)
      stop("disk full",
           fmt::format("{} MB free, below the {} MB kept free", free >> 20, options_.min_free_bytes >> 20));
    if (!stopping_ && Clock::now() >= next_sidecar) {
      next_sidecar = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(options_.sidecar_interval_s));
      try {
        write_progress_sidecar();
      } catch (const Error& e) {
        stop("write failed", e.what());
      }
    }
  }
  for (std::thread& t : encoders_) t.join();
  finish();
}

void Recorder::finish() {
  RecordingSidecar s;
  {
    std::lock_guard lock(mutex_);
    s = sidecar_;
    s.state = "complete";
    s.dropped_device = stats_.dropped_device;
    s.dropped_queue = stats_.dropped_queue;
    s.stop_reason = stats_.stop_reason;
    s.stop_detail = stats_.stop_detail;
  }
  fs::path result;
  std::string failure;
  try {
    const FrameFiles frames = complete_frames(partial_, /*remove_torn=*/true, /*decode_last=*/0);
    s.torn_frames = frames.torn;
    result = finish_recording(options_.folder, s, frames, hooks_, options_.min_free_bytes);
  } catch (const Error& e) {
    failure = e.what();
  }
  lock_.reset();
  {
    std::lock_guard lock(mutex_);
    sidecar_ = s;
    stats_.result = result;
    stats_.stop_detail = s.stop_detail;  // finishing may say why it kept a folder
    if (!failure.empty()) {
      stats_.failed = true;
      stats_.stop_detail += (stats_.stop_detail.empty() ? "not finished: " : "; not finished: ") + failure;
    }
    finished_ = true;
  }
  finished_cv_.notify_all();
}

RecorderStats Recorder::wait() {
  std::unique_lock lock(mutex_);
  finished_cv_.wait(lock, [&] { return finished_.load(); });
  lock.unlock();
  return stats();
}

RecorderStats Recorder::stats() const {
  std::lock_guard lock(mutex_);
  RecorderStats s = stats_;
  s.stopping = stopping_;
  s.finished = finished_;
  s.queue_fill = options_.queue_frames - free_.size();
  s.elapsed_s = static_cast<double>(last_timestamp_us_ - first_timestamp_us_) * 1e-6;
  return s;
}

}  // namespace objscan::capture
