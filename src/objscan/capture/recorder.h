// The recorder (no GUI): capture thread -> bounded queue -> encoder threads,
// each encoding a whole frame (JPEG colour, 16-bit PNG depth in mm) and
// writing its two files whole into <name>.partial/ as frames arrive
// (capture/recording_folder.h), with the sidecar rewritten while it records.
// On stop the queue drains and the folder becomes <name>.zip (stored,
// atomically renamed) or <name>/.
//
// push() never blocks: a full queue drops the frame and counts it; gaps in
// the device's frame numbers are counted too, and both go to the sidecar.
// A monitor thread checks the free space: minutes left are in stats(), and
// the recording stops cleanly before the disk is full (min_free_bytes). A
// write that fails stops it too, keeping every frame written whole before.
// After a crash, kill -9 or power loss every complete frame is on disk:
// capture/recovery.h finishes such recordings.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "objscan/capture/device.h"
#include "objscan/capture/disk.h"
#include "objscan/capture/recording_folder.h"
#include "objscan/capture/sidecar.h"

namespace objscan::capture {

struct RecorderOptions {
  std::filesystem::path folder = "recordings";  // where recordings go (created if missing)
  std::string name;               // the recording's name; empty: scan-YYYYmmdd-HHMMSS; never reused (-2, -3, ...)
  std::string layout = "zip";     // when stopped: "zip" (stored) or "folder"
  std::size_t queue_frames = 30;  // frames the queue holds: 1 s at 30 Hz of encoders falling behind
  int encoders = 2;       // encoder threads (bench_record: 7 ms of CPU a frame, 62 frames/s on a loaded 2-core machine)
  int jpeg_quality = 90;  // colour JPEG quality, 1 to 100
  int png_level = 1;      // depth PNG zlib level, 0 to 9 (1: a third of 6's CPU for 28% larger files)
  std::uint64_t min_free_bytes = std::uint64_t{256} << 20;  // stop cleanly when less than this is free
  double sidecar_interval_s = 1.0;  // the sidecar is rewritten at most this often while recording
  double monitor_interval_s = 0.2;  // how often free space is checked
  std::string app;                  // written to the sidecar, e.g. "objscan 0.1.0"
  // Throws InvalidArgument naming the field.
  void check() const;
};

struct RecorderStats {
  std::string name;                 // the recording's name
  std::filesystem::path folder;     // where it is
  bool stopping = false;            // stop() was called, or the recorder stopped itself
  bool finished = false;            // the zip or folder is complete (or finishing failed: failed)
  bool failed = false;              // finishing failed; the partial folder stays for recovery
  std::int64_t frames_pushed = 0;   // accepted into the queue
  std::int64_t frames_written = 0;  // both files written
  std::int64_t dropped_device = 0;  // gaps in the device's frame numbers
  std::int64_t dropped_queue = 0;   // the queue was full
  std::size_t queue_fill = 0, queue_capacity = 0;
  double elapsed_s = 0.0;  // device time from the first frame to the last pushed
  std::uint64_t bytes_written = 0;
  std::uint64_t free_bytes = 0;        // at the last check
  std::optional<double> minutes_left;  // of free space above min_free_bytes at the rate of writing
  std::string stop_reason, stop_detail;
  std::filesystem::path result;  // the finished recording (zip or folder); empty until then
  std::int64_t dropped() const { return dropped_device + dropped_queue; }
};

class Recorder {
 public:
  // Creates <folder>/<name>.partial (locked), the sidecar and the
  // intrinsics file, and starts the encoder and monitor threads. Throws
  // IoError when the folder is not writable or has less than
  // min_free_bytes free, InvalidArgument for bad options or a bad name.
  Recorder(const DeviceInfo& device, RecorderOptions options, RecorderHooks hooks = {});
  // Stops, drains and finishes if that was not done (waits for it).
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Copies the frame into the queue. Never blocks: false when the frame is
  // dropped (queue full: counted; stopped; a frame number not after the
  // last one).
  bool push(const CapturedFrame& frame);
  // No more frames: the queue drains and the recording is finished in the
  // background (stats().finished). The first reason given is kept.
  void stop(const std::string& reason = "requested", const std::string& detail = {});
  // Waits until it is finished.
  RecorderStats wait();
  RecorderStats stats() const;
  bool stopping() const { return stopping_.load(); }
  bool finished() const { return finished_.load(); }
  bool queue_has_room() const;
  const std::string& name() const { return sidecar_.name; }

 private:
  struct Slot {
    CapturedFrame frame;
  };
  void encode_loop(int index);
  void monitor_loop();
  void write_frame(const CapturedFrame& f, std::vector<std::uint8_t>& color, std::vector<std::uint8_t>& depth);
  bool drained() const;  // stopping, nothing queued, pending or being written (mutex_ held)
  void write_progress_sidecar();
  void finish();

  RecorderOptions options_;
  RecorderHooks hooks_;
  std::filesystem::path partial_;
  std::optional<RecordingLock> lock_;
  RecordingSidecar sidecar_;  // guarded by mutex_ after construction

  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;  // encoders: a slot is ready, or stopping
  std::condition_variable finished_cv_;
  std::vector<Slot> slots_;
  std::vector<std::size_t> free_;  // slot indices
  std::deque<std::size_t> ready_;  // slots holding frames, oldest first
  int pending_ = 0;                // slots taken by push() and being filled
  int busy_encoders_ = 0;
  bool write_failed_ = false;
  std::atomic<bool> stopping_{false};
  std::atomic<bool> finished_{false};
  RecorderStats stats_;
  std::optional<std::int64_t> last_number_;
  std::int64_t first_timestamp_us_ = 0, last_timestamp_us_ = 0;
  std::chrono::steady_clock::time_point first_write_;
  std::int64_t sidecar_frames_ = -1;  // frames in the last sidecar written
  std::vector<std::thread> encoders_;
  std::thread monitor_;
};

}  // namespace objscan::capture
