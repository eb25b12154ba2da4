#include "objscan/capture/frame.h"

#include <cmath>

#include "objscan/io/depth.h"

namespace objscan::capture {

void to_captured(const RgbdFrame& in, CapturedFrame& out) {
  io::depth_m_to_raw(in.depth_m, 1000.0, out.depth_mm);
  out.color = in.color;
  out.number = in.index;
  out.timestamp_us = std::llround(in.timestamp_s * 1e6);
}

void to_rgbd(const CapturedFrame& in, RgbdFrame& out, bool compute_intensity) {
  static const io::DepthDecoding kMillimetres{};
  io::depth_raw_to_m(in.depth_mm, kMillimetres, out.depth_m);
  out.color = in.color;
  out.index = in.number;
  out.timestamp_s = static_cast<double>(in.timestamp_us) * 1e-6;
  out.world_from_camera_gt.reset();
  if (compute_intensity) to_intensity(out.color, out.intensity);
}

}  // namespace objscan::capture
