// A frame as a camera delivers it: colour and depth in millimetres with the
// device's frame number and timestamp. The one conversion each way between
// it and RgbdFrame (depth in metres) lives here: replay and synth devices go
// RgbdFrame -> CapturedFrame, the live tracker CapturedFrame -> RgbdFrame.
#pragma once

#include <cstdint>

#include "objscan/core/frame.h"
#include "objscan/core/image.h"

namespace objscan::capture {

struct CapturedFrame {
  ImageRgb8 color;                // RGB, the depth image's size
  ImageU16 depth_mm;              // millimetres, 0 = no depth
  std::int64_t number = 0;        // the device's frame number: a gap is a frame the device dropped
  std::int64_t timestamp_us = 0;  // the device's capture time, microseconds
};

// in.depth_m rounded to mm (io::depth_m_to_raw: none, or beyond 65.534 m,
// is 0), the colour, in.index as the number and in.timestamp_s in us.
// Reuses out's buffers.
void to_captured(const RgbdFrame& in, CapturedFrame& out);

// The inverse: depth in metres, the colour, index and timestamp_s; the
// intensity only if compute_intensity (the tracker's preprocessing makes
// its own). Reuses out's buffers.
void to_rgbd(const CapturedFrame& in, RgbdFrame& out, bool compute_intensity = false);

}  // namespace objscan::capture
