#include "objscan/io/depth.h"

#include <algorithm>
#include <cmath>

#include "objscan/core/error.h"

namespace objscan::io {

void DepthDecoding::check() const {
  require(std::isfinite(depth_scale_per_m) && depth_scale_per_m > 0,
          "depth scale {} (raw units per metre) must be positive", depth_scale_per_m);
}

bool DepthDecoding::is_invalid(std::uint16_t v) const {
  return v == 0 || std::find(invalid_raw.begin(), invalid_raw.end(), v) != invalid_raw.end();
}

void depth_raw_to_m(const ImageU16& raw, const DepthDecoding& decoding, ImageF& depth_m) {
  depth_m.resize(raw.width(), raw.height());
  const float inv_scale = static_cast<float>(1.0 / decoding.depth_scale_per_m);
  // Values other than 0 that are invalid (at most a few): cleared in a second pass
  // so that the main loop stays branch-free and vectorisable.
  constexpr int kMaxExtra = 8;  // more than this: one general pass instead
  std::uint16_t extra[kMaxExtra];
  int n_extra = 0;
  bool general = false;
  for (std::uint16_t v : decoding.invalid_raw) {
    if (v == 0) continue;
    if (n_extra == kMaxExtra) general = true;
    else extra[n_extra++] = v;
  }
  for (int y = 0; y < raw.height(); ++y) {
    const std::uint16_t* in = raw.row(y);
    float* out = depth_m.row(y);
    for_each_in_runs<16>(raw.width(), [&](int x) { out[x] = static_cast<float>(in[x]) * inv_scale; });
    for (int k = 0; k < n_extra; ++k)
      for (int x = 0; x < raw.width(); ++x)
        if (in[x] == extra[k]) out[x] = 0.0f;
    if (general)
      for (int x = 0; x < raw.width(); ++x)
        if (decoding.is_invalid(in[x])) out[x] = 0.0f;
  }
}

void depth_m_to_raw(const ImageF& depth_m, double depth_scale_per_m, ImageU16& raw,
                    std::uint16_t max_raw) {
  require(std::isfinite(depth_scale_per_m) && depth_scale_per_m > 0,
          "depth scale {} (raw units per metre) must be positive", depth_scale_per_m);
  raw.resize(depth_m.width(), depth_m.height());
  const double limit = static_cast<double>(max_raw) + 0.5;
  for (int y = 0; y < depth_m.height(); ++y) {
    const float* in = depth_m.row(y);
    std::uint16_t* out = raw.row(y);
    for (int x = 0; x < depth_m.width(); ++x) {
      const double v = static_cast<double>(in[x]) * depth_scale_per_m;
      // !(v < limit) also catches NaN; rounding half away from zero (lround).
      out[x] = (v > 0.0 && v < limit) ? static_cast<std::uint16_t>(std::lround(v)) : 0;
    }
  }
}

}  // namespace objscan::io
