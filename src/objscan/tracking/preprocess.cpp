#include "objscan/tracking/preprocess.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/tracking/preprocess_kernel.h"

namespace objscan::tracking {

void PreprocessOptions::check() const {
  require(std::isfinite(depth_min_m) && depth_min_m >= 0.0, "preprocess depth_min_m must be >= 0, got {}", depth_min_m);
  require(std::isfinite(depth_max_m) && depth_max_m > depth_min_m,
          "preprocess depth_max_m must exceed depth_min_m ({}), got {}", depth_min_m, depth_max_m);
  require(bilateral_radius_px >= 1 && bilateral_radius_px <= 8, "preprocess bilateral_radius_px must be in [1, 8], got {}",
          bilateral_radius_px);
  require(std::isfinite(sigma_space_px) && sigma_space_px > 0.0, "preprocess sigma_space_px must be > 0, got {}",
          sigma_space_px);
  require(std::isfinite(sigma_range_m) && sigma_range_m > 0.0, "preprocess sigma_range_m must be > 0, got {}",
          sigma_range_m);
  color_registration.check();
}

namespace {

// Radius and spatial sigma scaled to the image width (the options are for 640 px).
struct Window {
  int radius;
  std::vector<float> space_w;  // (2r+1)^2 Gaussian weights
};

Window make_window(const PreprocessOptions& o, int width) {
  const bool small = width < 400;
  Window w;
  w.radius = small ? std::max(1, o.bilateral_radius_px / 2) : o.bilateral_radius_px;
  const double sigma = small ? o.sigma_space_px * 0.5 : o.sigma_space_px;
  const int n = 2 * w.radius + 1;
  w.space_w.resize(static_cast<std::size_t>(n) * n);
  for (int dy = -w.radius; dy <= w.radius; ++dy)
    for (int dx = -w.radius; dx <= w.radius; ++dx)
      w.space_w[(dy + w.radius) * n + dx + w.radius] =
          static_cast<float>(std::exp(-(dx * dx + dy * dy) / (sigma * sigma)));
  return w;
}

// out.intensity: from the registered colour where there is one, else from
// the frame's own intensity (registered where asked), else from its colour,
// else zeros.
void fill_intensity(const RgbdFrame& in, const PinholeCamera& camera, const ColorRegistration& reg,
                    PreprocessedFrame& out) {
  const int w = in.depth_m.width(), h = in.depth_m.height();
  if (!out.color.empty()) {
    to_intensity(out.color, out.intensity);
  } else if (!in.intensity.empty() && in.intensity.width() == w && in.intensity.height() == h) {
    if (reg.enabled) register_intensity(out.depth_m, in.intensity, camera, reg, out.intensity);
    else out.intensity = in.intensity;
  } else if (!in.color.empty()) {
    to_intensity(in.color, out.intensity);
  } else {
    out.intensity.resize(w, h, 0.0f);
  }
}

}  // namespace

// Rows and columns within `radius` of the border take the general path
// (bilateral_pixel, missing taps skipped); the interior runs bilateral_run on
// runs of kChunk pixels with every tap present. Both do the same
// arithmetic, so the output does not depend on which path a pixel takes.
void bilateral_filter(const ImageF& depth_m, const PreprocessOptions& options, ImageF& out) {
  const int w = depth_m.width(), h = depth_m.height();
  out.resize(w, h);
  const Window win = make_window(options, w);
  const int r = win.radius;
  const float s0 = static_cast<float>(options.sigma_range_m);
  parallel_rows(h, [&](int y) {
    const float* in = depth_m.row(y);
    float* o = out.row(y);
    const auto general = [&](int x) {
      o[x] = detail::bilateral_pixel(in[x], x, w, r, win.space_w.data(), detail::inv_sigma_range2(in[x], s0),
                                     [&](int dy) {
                                       const int yy = y + dy;
                                       return (yy < 0 || yy >= h) ? static_cast<const float*>(nullptr)
                                                                  : depth_m.row(yy) + x;
                                     });
    };
    int x = 0;
    if (y >= r && y < h - r && w - 2 * r >= detail::kChunk) {
      const float* rows[17];  // 2r+1 <= 17 (radius <= 8, checked by options)
      for (; x < r; ++x) general(x);
      float inv[detail::kChunk];
      for (; x < w - r; x += detail::kChunk) {
        x = std::min(x, w - r - detail::kChunk);  // the last run overlaps the one before (same values)
        for (int i = 0; i <= 2 * r; ++i) rows[i] = depth_m.row(y + i - r) + x;
        for (int k = 0; k < detail::kChunk; ++k) inv[k] = detail::inv_sigma_range2(in[x + k], s0);
        detail::bilateral_run(rows, r, win.space_w.data(), inv, o + x);
      }
      x = w - r;
    }
    for (; x < w; ++x) general(x);
  });
}

void preprocess(const RgbdFrame& in, const PreprocessOptions& options, PreprocessedFrame& out) {
  require(!options.color_registration.enabled, "preprocess: colour registration needs the camera");
  preprocess(in, PinholeCamera{}, options, out);
}

void preprocess(const RgbdFrame& in, const PinholeCamera& camera, const PreprocessOptions& options,
                PreprocessedFrame& out) {
  require(!in.depth_m.empty(), "preprocess: frame {} has no depth", in.index);
  const int w = in.depth_m.width(), h = in.depth_m.height();
  require(in.color.empty() || (in.color.width() == w && in.color.height() == h),
          "preprocess: frame {} colour is {}x{}, depth {}x{}", in.index, in.color.width(), in.color.height(), w, h);
  const float dmin = static_cast<float>(options.depth_min_m), dmax = static_cast<float>(options.depth_max_m);
  out.depth_m.resize(w, h);
  parallel_rows(h, [&](int y) {
    const float* d = in.depth_m.row(y);
    float* o = out.depth_m.row(y);
    for_each_in_runs<16>(w, [&](int x) { o[x] = detail::gate_depth(d[x], dmin, dmax); });
  });
  if (options.bilateral)
    bilateral_filter(out.depth_m, options, out.depth_filtered_m);
  else
    out.depth_filtered_m = out.depth_m;
  const ColorRegistration& reg = options.color_registration;
  if (reg.enabled && !in.color.empty())
    register_color(out.depth_m, in.color, camera, reg, out.color);
  else
    out.color = ImageRgb8();
  if (options.compute_intensity)
    fill_intensity(in, camera, reg, out);
  else
    out.intensity = ImageF();
}

ColorRegistrar::ColorRegistrar(const ColorRegistration& registration, double depth_min_m, double depth_max_m) {
  options_.color_registration = registration;
  options_.bilateral = false;
  options_.compute_intensity = false;
  options_.depth_min_m = depth_min_m;
  options_.depth_max_m = depth_max_m;
}

void ColorRegistrar::apply(const PinholeCamera& camera, RgbdFrame& frame) {
  if (!options_.color_registration.enabled || frame.color.empty()) return;
  preprocess(frame, camera, options_, out_);
  std::swap(frame.color, out_.color);
}

const RgbdFrame& ColorRegistrar::registered(const PinholeCamera& camera, const RgbdFrame& frame) {
  if (!options_.color_registration.enabled || frame.color.empty()) return frame;
  preprocess(frame, camera, options_, out_);
  copy_.depth_m = frame.depth_m;
  std::swap(copy_.color, out_.color);
  copy_.index = frame.index;
  copy_.timestamp_s = frame.timestamp_s;
  return copy_;
}

}  // namespace objscan::tracking
