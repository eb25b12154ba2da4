#include "objscan/segment/background.h"

#include <algorithm>

#include "objscan/core/error.h"

namespace objscan::segment {

void BackgroundOptions::check() const {
  require(samples >= 2, "background: samples must be >= 2 (got {})", samples);
  require(margin_m >= 0.0 && margin_m < 1.0, "background: margin_m must be in [0, 1) (got {})", margin_m);
  require(noise_sigmas >= 0.0, "background: noise_sigmas must be >= 0 (got {})", noise_sigmas);
}

BackgroundModel::BackgroundModel(int width, int height, const BackgroundOptions& options) : options_(options) {
  options_.check();
  far_.resize(width, height, 0.0f);
  second_.resize(width, height, 0.0f);
}

void BackgroundModel::add(const ImageF& depth_m) {
  require(depth_m.width() == far_.width() && depth_m.height() == far_.height(),
          "background: a {}x{} depth image for a {}x{} model", depth_m.width(), depth_m.height(), far_.width(),
          far_.height());
  const float* d = depth_m.data();
  float* f = far_.data();
  float* s = second_.data();
  const std::size_t n = depth_m.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float z = d[i];
    if (!(z > 0.0f)) continue;
    if (z > f[i]) {
      s[i] = f[i];
      f[i] = z;
    } else if (z > s[i]) {
      s[i] = z;
    }
  }
  ++frames_;
}

double BackgroundModel::coverage() const {
  if (second_.size() == 0) return 0.0;
  const std::size_t n = static_cast<std::size_t>(
      std::count_if(second_.data(), second_.data() + second_.size(), [](float z) { return z > 0.0f; }));
  return static_cast<double>(n) / static_cast<double>(second_.size());
}

BackgroundModel learn_background(io::FrameSource& source, const BackgroundOptions& options) {
  options.check();
  const PinholeCamera& camera = source.camera();
  BackgroundModel model(camera.width, camera.height, options);
  RgbdFrame frame;
  const auto count = source.frame_count();
  if (count && *count > 0) {
    const std::size_t n = std::min(options.samples, *count);
    for (std::size_t k = 0; k < n; ++k) {
      source.seek(n == 1 ? 0 : k * (*count - 1) / (n - 1));
      if (source.next(frame) == io::FrameStatus::kOk) model.add(frame.depth_m);
    }
  } else {  // unknown length: the first frames
    for (std::size_t k = 0; k < 4 * options.samples; ++k) {
      const io::FrameStatus st = source.next(frame);
      if (st == io::FrameStatus::kEnd) break;
      if (st == io::FrameStatus::kOk && k % 4 == 0) model.add(frame.depth_m);
    }
  }
  source.reset();
  require(model.frames() > 0, "{}: no readable frame to learn the background from", source.path().string());
  return model;
}

}  // namespace objscan::segment
