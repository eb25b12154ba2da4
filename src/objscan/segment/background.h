// The static background of a still camera: per pixel the far surface it
// sees when nothing is in front. Each pixel keeps the two largest depths of
// the frames it is shown (sampled across the scan, so every part of the
// background is seen while the object is elsewhere); the background is the
// second largest, so one far outlier (a flying pixel) does not count. A
// pixel is foreground where its depth is in front of that by more than a
// margin that grows with the sensor's noise (Nguyen et al. 2012: sigma_z =
// 0.0012 + 0.0019 (z - 0.4)^2 m).
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "objscan/core/image.h"
#include "objscan/io/frame_source.h"

namespace objscan::segment {

struct BackgroundOptions {
  std::size_t samples = 48;   // frames shown to the model, evenly spread over the scan
  double margin_m = 0.015;    // in front of the background by more than this (plus noise_sigmas sigma_z) is foreground
  double noise_sigmas = 4.0;  // ... and by more than this many standard deviations of the sensor's depth noise

  void check() const;
};

class BackgroundModel {
 public:
  BackgroundModel() = default;
  BackgroundModel(int width, int height, const BackgroundOptions& options);

  // Shows one frame's depth (metres, 0 = none) of the model's size.
  void add(const ImageF& depth_m);
  std::size_t frames() const { return frames_; }
  int width() const { return far_.width(); }
  int height() const { return far_.height(); }

  // The background depth of a pixel (0: never seen twice).
  float depth(int x, int y) const { return second_(x, y); }
  // Whether depth z (> 0) at pixel (x, y) lies in front of the background.
  bool in_front(int x, int y, float z) const {
    const float bg = second_(x, y);
    if (bg <= 0.0f) return true;
    const float dz = 0.4f < z ? z - 0.4f : 0.0f;
    const float sigma = 0.0012f + 0.0019f * dz * dz;
    return z < bg - static_cast<float>(options_.margin_m) - static_cast<float>(options_.noise_sigmas) * sigma;
  }
  // Share of pixels with a background depth.
  double coverage() const;

 private:
  BackgroundOptions options_;
  ImageF far_, second_;
  std::size_t frames_ = 0;
};

// Learns the background of `source` from options.samples frames spread over
// it (FrameSource::seek), then resets it to the first frame. Throws
// InvalidArgument if no frame is readable.
BackgroundModel learn_background(io::FrameSource& source, const BackgroundOptions& options);

}  // namespace objscan::segment
