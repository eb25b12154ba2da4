// The capture view of the paper (Choi et al. 2016, sec. 2): the live colour
// feed, colour coded so that the operator keeps the camera at a suitable
// distance: "everything that lies beyond 2 meters is colored red". Beyond
// that, pixels without depth and pixels nearer than the sensor's minimum
// range are shown distinctly, and the distance of the centre region is
// measured once per camera frame.
//
// The per-pixel code is a small inline function (classify, code_pixel) in
// integer arithmetic, so that a test can recompute every pixel of the view.
#pragma once

#include <cstdint>
#include <optional>

#include "objscan/capture/frame.h"
#include "objscan/core/image.h"

namespace objscan::capture {

struct LiveViewOptions {
  double far_m = 2.0;   // depth beyond this is tinted red (the paper's 2 m; --far)
  double near_m = 0.4;  // depth nearer than this (the Carmine's minimum range) is tinted yellow
  // Throws InvalidArgument unless 0 < near_m < far_m <= 65.
  void check() const;
};

enum class DepthClass : std::uint8_t {
  kNoDepth,  // the sensor gave no depth
  kNear,     // nearer than near_m
  kInRange,  // from near_m to far_m: shown in its own colour
  kFar,      // beyond far_m: red
};

// The thresholds in millimetres, as the per-pixel code uses them.
struct DepthThresholds {
  std::uint16_t near_mm = 400;
  std::uint16_t far_mm = 2000;
};
DepthThresholds thresholds(const LiveViewOptions& options);

inline DepthClass classify(std::uint16_t depth_mm, DepthThresholds t) {
  if (depth_mm == 0) return DepthClass::kNoDepth;
  if (depth_mm < t.near_mm) return DepthClass::kNear;
  return depth_mm > t.far_mm ? DepthClass::kFar : DepthClass::kInRange;
}

// Mixes `a` with `b`, weight w / 256 of b, rounded: (a (256 - w) + b w + 128) / 256.
inline std::uint8_t mix(std::uint8_t a, std::uint8_t b, int w) {
  return static_cast<std::uint8_t>((a * (256 - w) + b * w + 128) >> 8);
}

// The colours the code mixes in, and how much.
inline constexpr Rgb8 kFarTint{255, 0, 0};        // red: beyond far_m
inline constexpr Rgb8 kNearTint{255, 220, 0};     // yellow: too near for the sensor
inline constexpr Rgb8 kNoDepthTint{70, 80, 110};  // blue-grey: no depth
inline constexpr int kTintWeight = 150;           // of 256

inline Rgb8 tint(Rgb8 c, Rgb8 t) {
  return {mix(c.r, t.r, kTintWeight), mix(c.g, t.g, kTintWeight), mix(c.b, t.b, kTintWeight)};
}

// The displayed colour of a pixel of colour c and depth depth_mm.
inline Rgb8 code_pixel(Rgb8 c, std::uint16_t depth_mm, DepthThresholds t) {
  switch (classify(depth_mm, t)) {
    case DepthClass::kFar:
      return tint(c, kFarTint);
    case DepthClass::kNear:
      return tint(c, kNearTint);
    case DepthClass::kNoDepth:
      return tint(c, kNoDepthTint);
    case DepthClass::kInRange:
      break;
  }
  return c;
}

// The coded view of a frame (out: the frame's size; buffer reused).
void render_live_view(const CapturedFrame& frame, const LiveViewOptions& options, ImageRgb8& out);
// The same from a colour image (of the depth image's size) and depth in mm.
void render_live_view(const ImageRgb8& color, const ImageU16& depth_mm, const LiveViewOptions& options, ImageRgb8& out);

struct CentreDistance {
  std::optional<double> median_m;  // median depth of the region's pixels with depth, if any has
  double valid_fraction = 0.0;     // of the region's pixels with depth
};
// The distance of the centre region: the central region_fraction of the
// width and of the height (0.1: 64x48 of 640x480).
CentreDistance centre_distance(const ImageU16& depth_mm, double region_fraction = 0.1);

}  // namespace objscan::capture
