// Registration of colour to depth, for sensors whose colour and depth images
// are not registered (7-Scenes' raw Kinect v1 frames: the README gives the
// depth camera only, f = 585 px; the colour camera has f ~ 525 px and sits
// ~2.5 cm beside it, so at 320 px from the centre the two images disagree by
// ~30 px). Each depth pixel takes the colour where its 3D point projects into
// the colour camera (the registration the Kinect SDK and OpenNI do on the
// device); a pixel without depth takes the colour of its ray at infinity.
//
// The photometric term (Kerl 2013) warps a reference pixel with its depth and
// compares intensities: with unregistered colour it compares different
// surface points, and the error grows with the distance to the image centre
// and the rotation, biasing the estimate (on 7-Scenes redkitchen the mean
// photometric residual between frames 10 apart under ground-truth motion
// falls from 0.043 to 0.026 with the nominal Kinect v1 values below).
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "objscan/core/camera.h"
#include "objscan/core/image.h"

namespace objscan::tracking {

struct ColorRegistration {
  bool enabled = false;  // false: colour is already registered to depth (Redwood, TUM, synth)
  // The colour camera's intrinsics, in pixels of the depth image's size.
  double fx = 525.0, fy = 525.0, cx = 320.0, cy = 240.0;
  // A point P of the depth camera is at P + depth_to_color_m in the colour
  // camera (the cameras are taken as parallel), metres.
  Eigen::Vector3d depth_to_color_m = Eigen::Vector3d::Zero();

  // Kinect v1 nominal values for 640x480 (colour f = 525 px, principal
  // point at the centre, colour camera 2.5 cm along +x of the depth camera).
  static ColorRegistration kinect_v1();
  // Throws InvalidArgument naming the field for unusable values.
  void check() const;
};

// "none" (off), "kinect1" (kinect_v1()) or "fx,fy,cx,cy,tx,ty,tz" (the
// colour intrinsics and depth_to_color_m); throws InvalidArgument otherwise.
ColorRegistration parse_color_registration(const std::string& text);

namespace detail {

// The constants of the depth-to-colour pixel mapping, in float.
struct ColorProjection {
  float ifx, ify, dcx, dcy;  // the depth camera: 1 / f and principal point
  float fx, fy, cx, cy;      // the colour camera
  float tx, ty, tz;          // depth_to_color_m
};
inline ColorProjection color_projection(const PinholeCamera& d, const ColorRegistration& r) {
  return {float(1.0 / d.fx), float(1.0 / d.fy), float(d.cx), float(d.cy), float(r.fx), float(r.fy), float(r.cx),
          float(r.cy), float(r.depth_to_color_m.x()), float(r.depth_to_color_m.y()), float(r.depth_to_color_m.z())};
}

// Where depth pixel (x, y) with depth z (0 = none: the ray's point at
// infinity) lands in the colour image.
inline Eigen::Vector2f color_coordinate(float x, float y, float z, const ColorProjection& p) {
  const float xn = (x - p.dcx) * p.ifx, yn = (y - p.dcy) * p.ify, pz = z + p.tz;
  if (!(z > 0.0f) || !(pz > 1e-6f)) return {p.fx * xn + p.cx, p.fy * yn + p.cy};
  const float iz = 1.0f / pz;
  return {p.fx * (xn * z + p.tx) * iz + p.cx, p.fy * (yn * z + p.ty) * iz + p.cy};
}

}  // namespace detail

// The colour (and intensity) resampled onto the depth camera's pixel grid:
// bilinear, clamped at the borders. depth_m (gated, 0 = none) gives each
// pixel's depth; color and depth must have depth_camera's size.
void register_color(const ImageF& depth_m, const ImageRgb8& color, const PinholeCamera& depth_camera,
                    const ColorRegistration& registration, ImageRgb8& out);
void register_intensity(const ImageF& depth_m, const ImageF& intensity, const PinholeCamera& depth_camera,
                        const ColorRegistration& registration, ImageF& out);

}  // namespace objscan::tracking
