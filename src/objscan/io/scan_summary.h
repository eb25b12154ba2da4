// What a scan holds, measured by reading it: the facts `objscan info` prints.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"

namespace objscan::io {

struct ScanSummaryOptions {
  std::size_t max_listed = 20;  // most bad-frame messages, missing numbers, out-of-order frames listed
  std::size_t max_frames = 0;   // read at most this many frames (0 = all)
  void check() const;           // (every value is valid; kept for the options convention)
};

// Depth statistics over the valid pixels of the frames read.
struct DepthStats {
  double valid_fraction = 0.0;  // valid pixels / all pixels of the frames read
  double min_m = 0.0;           // smallest valid depth (0 if none)
  double max_m = 0.0;           // largest valid depth
  double p01_m = 0.0, p50_m = 0.0, p99_m = 0.0;  // percentiles, to the nearest mm
};

struct ScanSummary {
  std::string format;
  std::string path;
  PinholeCamera camera;
  std::string camera_origin;
  double depth_scale_per_m = 0.0;
  std::optional<std::size_t> frames_listed;  // FrameSource::frame_count() (the selected frames)
  FrameSelection selection;                  // FrameSource::selection(): which of the scan's frames were read
  std::size_t frames_read = 0;   // frames visited (ok + bad)
  std::size_t frames_ok = 0;
  std::size_t frames_bad = 0;
  std::vector<std::string> bad_messages;  // the first max_listed
  std::size_t frames_with_ground_truth = 0;
  std::int64_t first_index = 0, last_index = 0;
  bool missing_counted = true;             // false under a stride > 1, whose gaps are no loss
  std::size_t missing_count = 0;           // frame numbers absent between first and last (if counted)
  std::vector<std::int64_t> missing;       // the first max_listed of them
  bool has_timestamps = false;
  double first_timestamp_s = 0.0, last_timestamp_s = 0.0;
  double duration_s = 0.0;                 // last - first timestamp
  double rate_hz = 0.0;                    // (frames - 1) / duration, 0 without timestamps
  std::size_t out_of_order_count = 0;      // frames whose timestamp is not after the previous one
  std::vector<std::int64_t> out_of_order;  // their frame numbers (the first max_listed)
  DepthStats depth;
};

// Reads the source from its first frame to the end (or max_frames); reports
// into `progress` if given. Bad frames are counted, not thrown.
ScanSummary summarize_scan(FrameSource& source, const ScanSummaryOptions& options = {},
                           Progress* progress = nullptr);

}  // namespace objscan::io
