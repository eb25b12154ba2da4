#include "objscan/core/frame.h"

#include <cmath>

#include "objscan/core/parallel.h"

namespace objscan {

void to_intensity(const ImageRgb8& color, ImageF& out) {
  out.resize(color.width(), color.height());
  constexpr float kScale = 1.0f / 255.0f;
  parallel_rows(color.height(), [&](int y) {
    const Rgb8* in = color.row(y);
    float* o = out.row(y);
    for_each_in_runs<16>(color.width(), [&](int x) {
      o[x] = (0.299f * in[x].r + 0.587f * in[x].g + 0.114f * in[x].b) * kScale;
    });
  }, 32);
}

double valid_depth_fraction(const ImageF& depth_m) {
  if (depth_m.empty()) return 0.0;
  std::size_t valid = 0;
  for (int y = 0; y < depth_m.height(); ++y) {
    const float* d = depth_m.row(y);
    for (int x = 0; x < depth_m.width(); ++x) valid += (d[x] > 0.0f && std::isfinite(d[x]));
  }
  return static_cast<double>(valid) / static_cast<double>(depth_m.size());
}

}  // namespace objscan
