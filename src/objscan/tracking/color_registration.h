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
#include <cstdint>
#include <optional>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
// The registration a --color-camera value names: "auto" is kinect1 where the
// source says its colour is not registered to depth
// (FrameSource::color_registered(): raw Kinect v1, 7-Scenes), else none;
// anything else as parse_color_registration.
ColorRegistration color_registration_for(const std::string& text, bool source_color_registered);
// The same, where the source says where its colour camera is (a RealSense
// bag's or a .sens file's own calibration): "auto" is that camera.
ColorRegistration color_registration_for(const std::string& text, bool source_color_registered,
                                         const std::optional<ColorRegistration>& source_camera);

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
// infinity) lands in the colour image. Selects, no branch, so that a loop of
// it vectorises (the two cases compute what they would alone).
inline Eigen::Vector2f color_coordinate(float x, float y, float z, const ColorProjection& p) {
  const float xn = (x - p.dcx) * p.ifx, yn = (y - p.dcy) * p.ify, pz = z + p.tz;
  const bool seen = z > 0.0f && pz > 1e-6f;
  const float iz = 1.0f / (seen ? pz : 1.0f);
  const float u_seen = p.fx * (xn * z + p.tx) * iz + p.cx, v_seen = p.fy * (yn * z + p.ty) * iz + p.cy;
  const float u_inf = p.fx * xn + p.cx, v_inf = p.fy * yn + p.cy;
  return {seen ? u_seen : u_inf, seen ? v_seen : v_inf};
}

// Bilinear interpolation of an RGB8 image at fractions (wx, wy) / 256 of the
// way from texel a[0] to a[1] and from row a to row c (a[0], a[1], c[0],
// c[1] the four texels): 8-bit fixed-point weights, rounded to nearest.
// Integer maths, exact: (256-wx)(256-wy) a0 + wx(256-wy) a1 + (256-wx)wy c0
// + wx wy c1, plus 2^15, over 2^16.
inline Rgb8 bilinear_rgb8(const Rgb8* a, const Rgb8* c, int wx, int wy) {
  const auto ch = [&](std::uint8_t p00, std::uint8_t p10, std::uint8_t p01, std::uint8_t p11) {
    const int top = (256 - wx) * p00 + wx * p10, bottom = (256 - wx) * p01 + wx * p11;
    return static_cast<std::uint8_t>(((256 - wy) * top + wy * bottom + 32768) >> 16);
  };
  return Rgb8{ch(a[0].r, a[1].r, c[0].r, c[1].r), ch(a[0].g, a[1].g, c[0].g, c[1].g),
              ch(a[0].b, a[1].b, c[0].b, c[1].b)};
}

#if defined(__SSE2__)
// The same, bit for bit, three channels at once (SSE2, so every x86-64 CPU).
// Reads 8 bytes at a and at c (the two texels and 2 bytes past them): a[2]
// must be inside the image. The row sums (256-wx) p0 + wx p1 <= 65280 fit
// 16-bit lanes; the column sum <= 2^24, so float holds it (and the +2^15,
// and the exact division by 2^16) without rounding.
inline Rgb8 bilinear_rgb8_sse2(const Rgb8* a, const Rgb8* c, int wx, int wy) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i pa = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(a)), zero);
  const __m128i pc = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(c)), zero);
  const __m128i wl = _mm_set1_epi16(static_cast<short>(256 - wx)), wr = _mm_set1_epi16(static_cast<short>(wx));
  // Lanes 0-2: (256 - wx) p0 + wx p1, p1 three lanes (one texel) further on.
  const auto row = [&](__m128i p) {
    return _mm_add_epi16(_mm_mullo_epi16(p, wl), _mm_srli_si128(_mm_mullo_epi16(p, wr), 6));
  };
  const __m128 top = _mm_cvtepi32_ps(_mm_unpacklo_epi16(row(pa), zero));
  const __m128 bottom = _mm_cvtepi32_ps(_mm_unpacklo_epi16(row(pc), zero));
  const __m128 sum = _mm_add_ps(_mm_mul_ps(top, _mm_set1_ps(static_cast<float>(256 - wy))),
                                _mm_mul_ps(bottom, _mm_set1_ps(static_cast<float>(wy))));
  const __m128 scaled = _mm_mul_ps(_mm_add_ps(sum, _mm_set1_ps(32768.0f)), _mm_set1_ps(1.0f / 65536.0f));
  const __m128i q = _mm_cvttps_epi32(scaled);
  const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(q, q), zero);
  const auto v = static_cast<std::uint32_t>(_mm_cvtsi128_si32(bytes));
  return Rgb8{static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v >> 16)};
}
#endif

}  // namespace detail

// The colour (and intensity) resampled onto the depth camera's pixel grid:
// bilinear, clamped at the borders. depth_m (gated, 0 = none) gives each
// pixel's depth; color and depth must have depth_camera's size.
void register_color(const ImageF& depth_m, const ImageRgb8& color, const PinholeCamera& depth_camera,
                    const ColorRegistration& registration, ImageRgb8& out);
void register_intensity(const ImageF& depth_m, const ImageF& intensity, const PinholeCamera& depth_camera,
                        const ColorRegistration& registration, ImageF& out);

}  // namespace objscan::tracking
