// Colour-to-depth registration: a colour camera with other intrinsics,
// 2.5 cm beside the depth camera (Kinect v1), renders the synth tabletop;
// registered onto the depth camera's grid, its colour matches what a colour
// camera at the depth camera would have seen.
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "objscan/synth/path.h"
#include "objscan/synth/render.h"
#include "objscan/synth/scenes.h"
#include "objscan/tracking/color_registration.h"
#include "objscan/tracking/preprocess.h"

namespace objscan::tracking {
namespace {

// Mean |difference| of grey levels over pixels with depth, away from depth
// edges (where either view may see an occluded surface) and the border.
double mean_grey_difference(const ImageF& depth, const ImageRgb8& a, const ImageRgb8& b) {
  ImageF ga, gb;
  to_intensity(a, ga);
  to_intensity(b, gb);
  double sum = 0.0;
  int n = 0;
  for (int y = 40; y < depth.height() - 40; ++y)
    for (int x = 40; x < depth.width() - 40; ++x) {
      const float z = depth(x, y);
      if (!(z > 0.0f)) continue;
      bool edge = false;
      for (int d = -6; d <= 6 && !edge; ++d)
        edge = std::abs(depth(x + d, y) - z) > 0.02f * z || std::abs(depth(x, y + d) - z) > 0.02f * z;
      if (edge) continue;
      sum += std::abs(ga(x, y) - gb(x, y));
      ++n;
    }
  EXPECT_GT(n, 20000);
  return sum / n;
}

TEST(ColorRegistration, RegisteredColourMatchesTheDepthCamerasView) {
  const synth::Scene scene = synth::make_scene("tabletop");
  const Pose world_from_depth = synth::make_path("orbit", {})[40].world_from_camera;
  PinholeCamera depth_cam = PinholeCamera::primesense();
  depth_cam.fx = depth_cam.fy = 585.0;
  const ColorRegistration reg = ColorRegistration::kinect_v1();
  PinholeCamera color_cam = depth_cam;
  color_cam.fx = reg.fx, color_cam.fy = reg.fy, color_cam.cx = reg.cx, color_cam.cy = reg.cy;
  // P (depth camera) is at P + t in the colour camera: world_from_color = world_from_depth * (-t).
  Pose world_from_color = world_from_depth;
  world_from_color.translation() -= world_from_depth.linear() * reg.depth_to_color_m;

  synth::RenderBuffers at_depth, at_color;
  synth::render_exact(scene, depth_cam, world_from_depth, {}, at_depth);
  synth::render_exact(scene, color_cam, world_from_color, {}, at_color);
  ImageRgb8 registered;
  register_color(at_depth.depth_m, at_color.color, depth_cam, reg, registered);

  const double raw = mean_grey_difference(at_depth.depth_m, at_depth.color, at_color.color);
  const double after = mean_grey_difference(at_depth.depth_m, at_depth.color, registered);
  RecordProperty("raw", std::to_string(raw));
  RecordProperty("registered", std::to_string(after));
  EXPECT_LT(after, 0.25 * raw) << raw << " -> " << after;
  EXPECT_LT(after, 0.02);

  // Through preprocess: the intensity is the registered colour's.
  RgbdFrame f;
  f.depth_m = at_depth.depth_m;
  f.color = at_color.color;
  PreprocessOptions o;
  o.color_registration = reg;
  PreprocessedFrame out;
  preprocess(f, depth_cam, o, out);
  ASSERT_EQ(out.color.width(), depth_cam.width);
  ImageF expected;
  to_intensity(registered, expected);
  EXPECT_FLOAT_EQ(out.intensity(320, 240), expected(320, 240));
  EXPECT_THROW(preprocess(f, o, out), InvalidArgument);  // needs the camera
}

// The 8-bit fixed-point bilinear sample: the SSE2 form equals the integer
// formula for every weight pair, and the formula interpolates (exact at the
// corners, a blend of them in between).
TEST(ColorRegistration, BilinearSampleIsExactAndTheSimdFormAgrees) {
  std::uint32_t state = 12345u;
  const auto next = [&] { return static_cast<std::uint8_t>((state = state * 1664525u + 1013904223u) >> 24); };
  Rgb8 a[3], c[3];
  for (int trial = 0; trial < 8; ++trial) {
    for (int k = 0; k < 3; ++k) a[k] = Rgb8{next(), next(), next()}, c[k] = Rgb8{next(), next(), next()};
    if (trial == 0) a[0] = c[1] = Rgb8{255, 255, 255}, a[1] = c[0] = Rgb8{0, 0, 0};
    EXPECT_EQ(detail::bilinear_rgb8(a, c, 0, 0).g, a[0].g);
    EXPECT_EQ(detail::bilinear_rgb8(a, c, 256, 0).r, a[1].r);
    EXPECT_EQ(detail::bilinear_rgb8(a, c, 0, 256).b, c[0].b);
    EXPECT_EQ(detail::bilinear_rgb8(a, c, 256, 256).g, c[1].g);
    for (int wy = 0; wy <= 256; ++wy)
      for (int wx = 0; wx <= 256; ++wx) {
        const Rgb8 s = detail::bilinear_rgb8(a, c, wx, wy);
        const double fx = wx / 256.0, fy = wy / 256.0;
        const double r = (1 - fy) * ((1 - fx) * a[0].r + fx * a[1].r) + fy * ((1 - fx) * c[0].r + fx * c[1].r);
        ASSERT_NEAR(s.r, r, 0.5 + 1e-9) << wx << " " << wy;
#if defined(__SSE2__)
        const Rgb8 v = detail::bilinear_rgb8_sse2(a, c, wx, wy);
        ASSERT_TRUE(v.r == s.r && v.g == s.g && v.b == s.b) << "trial " << trial << " wx " << wx << " wy " << wy;
#endif
      }
  }
}

TEST(ColorRegistration, ParsesPresetsAndValues) {
  EXPECT_FALSE(parse_color_registration("none").enabled);
  const ColorRegistration k = parse_color_registration("kinect1");
  EXPECT_TRUE(k.enabled);
  EXPECT_EQ(k.fx, 525.0);
  const ColorRegistration v = parse_color_registration("520,521,319.5,239.5,-0.02,0,0");
  EXPECT_EQ(v.fy, 521.0);
  EXPECT_EQ(v.depth_to_color_m.x(), -0.02);
  EXPECT_THROW(parse_color_registration("520,521"), InvalidArgument);
  EXPECT_THROW(parse_color_registration("a,b,c,d,e,f,g"), InvalidArgument);
  EXPECT_THROW(parse_color_registration("0,521,319.5,239.5,0,0,0"), InvalidArgument);
}

}  // namespace
}  // namespace objscan::tracking
