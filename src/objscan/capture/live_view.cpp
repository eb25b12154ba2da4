#include "objscan/capture/live_view.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "objscan/core/error.h"

namespace objscan::capture {

void LiveViewOptions::check() const {
  require(std::isfinite(near_m) && std::isfinite(far_m) && near_m > 0 && near_m < far_m && far_m <= 65.0,
          "live view: need 0 < near ({} m) < far ({} m) <= 65 m", near_m, far_m);
}

DepthThresholds thresholds(const LiveViewOptions& options) {
  options.check();
  return {static_cast<std::uint16_t>(std::lround(options.near_m * 1000.0)),
          static_cast<std::uint16_t>(std::lround(options.far_m * 1000.0))};
}

void render_live_view(const CapturedFrame& frame, const LiveViewOptions& options, ImageRgb8& out) {
  render_live_view(frame.color, frame.depth_mm, options, out);
}

void render_live_view(const ImageRgb8& color, const ImageU16& depth_mm, const LiveViewOptions& options,
                      ImageRgb8& out) {
  const DepthThresholds t = thresholds(options);
  const int w = depth_mm.width(), h = depth_mm.height();
  require(color.width() == w && color.height() == h, "live view: colour {}x{} and depth {}x{} differ", color.width(),
          color.height(), w, h);
  out.resize(w, h);
  for (int y = 0; y < h; ++y) {
    const Rgb8* c = color.row(y);
    const std::uint16_t* d = depth_mm.row(y);
    Rgb8* o = out.row(y);
    for (int x = 0; x < w; ++x) o[x] = code_pixel(c[x], d[x], t);
  }
}

CentreDistance centre_distance(const ImageU16& depth_mm, double region_fraction) {
  require(region_fraction > 0 && region_fraction <= 1, "centre region fraction {} must be in (0, 1]", region_fraction);
  const int w = depth_mm.width(), h = depth_mm.height();
  if (w == 0 || h == 0) return {};
  const int rw = std::max(1, static_cast<int>(std::lround(w * region_fraction)));
  const int rh = std::max(1, static_cast<int>(std::lround(h * region_fraction)));
  const int x0 = (w - rw) / 2, y0 = (h - rh) / 2;
  std::vector<std::uint16_t> values;
  values.reserve(static_cast<std::size_t>(rw) * rh);
  for (int y = y0; y < y0 + rh; ++y)
    for (int x = x0; x < x0 + rw; ++x)
      if (const std::uint16_t v = depth_mm(x, y); v != 0) values.push_back(v);
  CentreDistance out;
  if (rw * rh > 0) out.valid_fraction = static_cast<double>(values.size()) / (static_cast<double>(rw) * rh);
  if (values.empty()) return out;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  out.median_m = *mid * 1e-3;
  return out;
}

}  // namespace objscan::capture
