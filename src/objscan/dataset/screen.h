// Screening: the checks the paper's authors did by hand, as measurements
// with thresholds. A scan is flagged when it is too short, has too little
// valid depth, has dropped frames (gaps in frame numbers or timestamps),
// frames out of order (timestamps going back), too fast motion (too many
// consecutive frame pairs whose depth changes a lot), unreadable frames, or
// the same content as another scan (content hash). Each flag is a reason.
// Screening also tells stationary from handheld scans (segment/mode.h, the
// detector reconstruct --mode auto uses) and fills the catalog's mode where
// it is unknown (the public metadata does not say).
#pragma once

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/dataset/catalog.h"

namespace objscan::dataset {

struct ScreenOptions {
  std::size_t min_frames = 100;        // fewer frames is "too short"
  double min_duration_s = 3.0;         // a shorter recording is "too short" (if timestamped)
  double min_valid_depth = 0.3;        // mean fraction of pixels with valid depth
  double gap_factor = 2.5;             // an interval over gap_factor x the median one drops frames
  double max_dropped_fraction = 0.05;  // dropped frames / frames before the scan is flagged
  std::size_t max_out_of_order = 0;    // frames whose timestamp is not after the previous one
  double max_bad_fraction = 0.0;       // frames that cannot be read / frames
  double motion_change_m = 0.05;       // a sampled pixel whose depth changes more has moved
  double fast_pair_moved = 0.5;        // a frame pair with more moved pixels than this is fast
  double max_fast_pairs = 0.1;         // fast pairs / pairs before the scan is flagged
  int sample_step = 4;                 // motion: every sample_step-th pixel in x and y
  bool check_duplicates = true;        // flag scans whose content hash another scan has
  // Throws InvalidArgument for values out of range.
  void check() const;
  nlohmann::json to_json() const;
};

// What was measured on one scan.
struct ScreenMeasures {
  std::size_t frames = 0, bad_frames = 0;
  bool has_timestamps = false;
  double duration_s = 0.0;
  double median_interval_s = 0.0;
  double mean_valid_depth = 0.0;
  std::size_t missing_numbers = 0;   // frame numbers absent between first and last
  std::size_t time_gap_drops = 0;    // frames implied missing by long intervals
  std::size_t out_of_order = 0;
  std::size_t pairs = 0, fast_pairs = 0;
  int width = 0, height = 0;
  // The scan's mode as segment::detect_mode decides it from the first
  // seconds ("stationary" / "handheld"; "" if unreadable), and its measure.
  std::string mode;
  double mode_static_share = 0.0;
  std::size_t dropped() const { return std::max(missing_numbers, time_gap_drops); }
  nlohmann::json to_json() const;
};

// Measures one scan (any format open_frame_source reads) and judges it;
// duplicates are not judged here. A scan that cannot be opened is flagged
// "unreadable" with the error, not thrown.
ScreenRecord screen_scan(const std::filesystem::path& path, const ScreenOptions& options,
                         ScreenMeasures* measures = nullptr);

struct ScreenSummary {
  std::size_t screened = 0;                  // scans measured by this call
  std::size_t skipped = 0;                   // already screened with the same options
  std::size_t passed = 0, flagged = 0;       // over all selected scans
  std::map<std::string, std::size_t> flags;  // reason kind ("too short", ...) -> scans
};

// Screens the selected scans with local data, `jobs` at a time, recording
// each outcome (and the scan's facts: frames, duration, size, hash) as it
// finishes; scans screened before with the same options are skipped unless
// `force`. Then flags duplicates among all hashed scans of the catalog.
ScreenSummary screen_catalog(Catalog& catalog, const ScanFilter& filter,
                             const ScreenOptions& options, int jobs, bool force,
                             const std::atomic<bool>* cancel = nullptr,
                             const std::function<void(const ScreenRecord&)>& on_done = {});

// The kind of a reason: its text before the first ':' ("too short").
std::string reason_kind(const std::string& reason);

}  // namespace objscan::dataset
