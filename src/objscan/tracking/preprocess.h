// Preprocessing of a frame before odometry (KinectFusion, Newcombe et al.
// 2011, sec. 3.2): depth outside [depth_min, depth_max] or not finite becomes
// invalid (0), then a bilateral filter (eq. (2) there) smooths the sensor's
// noise while keeping depth edges; intensity comes from colour (Kerl et al.
// 2013: 0.299 R + 0.587 G + 0.114 B in [0, 1]) where the frame lacks it.
//
// The gated, unfiltered depth is kept too: the TSDF fuses it (averaging over
// frames is the better filter), tracking uses the filtered one.
#pragma once

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/image.h"
#include "objscan/tracking/color_registration.h"

namespace objscan::tracking {

struct PreprocessOptions {
  double depth_min_m = 0.1;       // nearer readings are invalid
  double depth_max_m = 3.0;       // farther readings are invalid
  bool bilateral = true;          // apply the bilateral filter to the tracking depth
  int bilateral_radius_px = 2;    // half-width of the window (5x5 at 2), at 640x480; halved below 400 px wide
  double sigma_space_px = 4.5;    // spatial sigma, pixels (KinectFusion's sigma_s); scaled like the radius
  double sigma_range_m = 0.03;    // range sigma at 1 m depth; grows as z^2 like the sensor's noise
  // Resample colour onto the depth image's grid (color_registration.h), for
  // sensors that do not register colour to depth themselves; off by default.
  ColorRegistration color_registration;
  // Fill PreprocessedFrame::intensity (odometry's photometric term); off for
  // callers that only want the gated depth and registered colour.
  bool compute_intensity = true;

  // Throws InvalidArgument naming the field for unusable values.
  void check() const;
};

// The outputs, buffers reused from frame to frame.
struct PreprocessedFrame {
  ImageF depth_m;           // gated depth (0 = invalid): what the TSDF integrates
  ImageF depth_filtered_m;  // gated and bilateral-filtered: what odometry uses
  ImageF intensity;         // [0, 1], from colour if the frame has none (registered to depth); empty without compute_intensity
  ImageRgb8 color;          // the registered colour, only with color_registration (else empty)
};

// Preprocesses `in` (taken by `camera`, the depth camera) into `out`
// (parallel over rows; deterministic). Throws InvalidArgument if the frame
// has no depth, or colour of another size.
void preprocess(const RgbdFrame& in, const PinholeCamera& camera, const PreprocessOptions& options,
                PreprocessedFrame& out);
// The same without colour registration (throws InvalidArgument if the
// options ask for it: it needs the camera).
void preprocess(const RgbdFrame& in, const PreprocessOptions& options, PreprocessedFrame& out);

// The bilateral filter alone, on an already gated depth image.
void bilateral_filter(const ImageF& depth_m, const PreprocessOptions& options, ImageF& out);

// Colour resampled onto the depth camera (color_registration.h) for frames
// fused outside the tracker (objscan integrate, the high-fidelity pipeline's
// fragment clouds and final fusion), as the tracker's preprocessing does.
// Does nothing where the registration is off or the frame has no colour.
class ColorRegistrar {
 public:
  ColorRegistrar(const ColorRegistration& registration, double depth_min_m, double depth_max_m);
  // Replaces frame.color by the registered colour.
  void apply(const PinholeCamera& camera, RgbdFrame& frame);
  // `frame` itself, or a copy with the registered colour (valid until the next call).
  const RgbdFrame& registered(const PinholeCamera& camera, const RgbdFrame& frame);

 private:
  PreprocessOptions options_;
  PreprocessedFrame out_;
  RgbdFrame copy_;
};

}  // namespace objscan::tracking
