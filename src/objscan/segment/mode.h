// Which kind of scan a recording is (Choi et al. 2016, sec. 3: "stationary"
// scans walk the camera around a static object; "handheld" ones turn the
// object in the hands in front of a still camera). From the first seconds:
// the first frame's depth is compared with frames spread over window_s; a
// pixel is static where both frames see depth within max(agree_m,
// agree_ratio * z) of each other. A still camera keeps its background
// static (only the object and the hands change), a moving camera changes
// nearly every pixel: the scan is handheld when even the least static of
// the pairs keeps min_static_share of its pixels over at least min_span_s
// (a camera that has barely moved yet looks still: a shorter scan is taken
// as stationary, the paper's common case).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/io/frame_source.h"

namespace objscan::segment {

enum class ScanMode { kStationary, kHandheld };
const char* to_string(ScanMode mode);

struct ModeOptions {
  double window_s = 4.0;      // compare the first frame with frames up to this many seconds later
  int pairs = 6;              // frames compared, evenly spread over the window
  double assumed_fps = 30.0;  // frame rate of a scan without timestamps (the sensors' own)
  double agree_m = 0.01;      // depths agree within max(agree_m, agree_ratio * z)
  double agree_ratio = 0.02;
  double min_static_share = 0.6;  // handheld when every pair keeps at least this share static
  double min_span_s = 2.0;        // ... over at least this many seconds (shorter scans: stationary)
  double min_valid_share = 0.05;  // pairs seeing less common depth (share of pixels) say nothing
  int step_px = 4;                // every step_px-th pixel in x and y (at 640 px wide)

  void check() const;
};

struct ModeEvidence {
  ScanMode mode = ScanMode::kStationary;
  std::vector<double> seconds;       // of each compared frame after the first
  std::vector<double> static_share;  // static share of the pixels both frames see, per pair
  double least_static_share = 0.0;   // the smallest of those (the decision's measure)
  bool decided = false;              // enough pairs saw depth over min_span_s (else stationary by default)
  std::string reason;                // one line: the measure against the threshold

  nlohmann::json to_json() const;
};

// Reads the scan's first frame and those about k * window_s / pairs later
// (FrameSource::seek, positions from the first frame interval or the
// assumed rate; frame by frame where the length is unknown), decides, and
// resets the source.
ModeEvidence detect_mode(io::FrameSource& source, const ModeOptions& options = {});

}  // namespace objscan::segment
