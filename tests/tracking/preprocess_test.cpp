// Preprocessing: range gating and the KinectFusion bilateral filter.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tracking/preprocess_kernel.h"

namespace objscan::tracking {
namespace {

RgbdFrame flat_frame(int w, int h, float depth) {
  RgbdFrame f;
  f.depth_m.resize(w, h, depth);
  f.color.resize(w, h, Rgb8{100, 150, 200});
  return f;
}

double rms_about(const ImageF& img, float value, int x0, int x1, int y0, int y1) {
  double s = 0.0;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      s += (img(x, y) - value) * (img(x, y) - value);
      ++n;
    }
  return std::sqrt(s / n);
}

TEST(Preprocess, InvalidAndOutOfRangeDepthBecomesZero) {
  RgbdFrame f = flat_frame(64, 48, 1.0f);
  f.depth_m(1, 1) = std::numeric_limits<float>::quiet_NaN();
  f.depth_m(2, 1) = std::numeric_limits<float>::infinity();
  f.depth_m(3, 1) = 0.05f;
  f.depth_m(4, 1) = 5.0f;
  f.depth_m(5, 1) = -1.0f;
  PreprocessOptions o;
  PreprocessedFrame out;
  preprocess(f, o, out);
  for (int x = 1; x <= 5; ++x) {
    EXPECT_EQ(out.depth_m(x, 1), 0.0f) << x;
    EXPECT_EQ(out.depth_filtered_m(x, 1), 0.0f) << x;
  }
  EXPECT_EQ(out.depth_m(10, 10), 1.0f);
  EXPECT_FLOAT_EQ(out.depth_filtered_m(10, 10), 1.0f);  // a constant stays constant
  // Intensity from colour: 0.299 R + 0.587 G + 0.114 B in [0, 1].
  EXPECT_NEAR(out.intensity(3, 3), (0.299 * 100 + 0.587 * 150 + 0.114 * 200) / 255.0, 1e-5);
}

TEST(Preprocess, WithoutIntensityTheDepthIsTheSameAndNoIntensityIsLeft) {
  RgbdFrame f = flat_frame(64, 48, 1.0f);
  f.depth_m(7, 5) = 0.05f;
  PreprocessOptions o;
  PreprocessedFrame with, without;
  preprocess(f, o, with);
  ASSERT_FALSE(with.intensity.empty());
  without = with;  // a reused buffer: last frame's intensity must not stay
  o.compute_intensity = false;
  preprocess(f, o, without);
  EXPECT_TRUE(without.intensity.empty());
  EXPECT_TRUE(without.depth_m == with.depth_m);
  EXPECT_TRUE(without.depth_filtered_m == with.depth_filtered_m);
}

TEST(Preprocess, BilateralFilterReducesNoiseAndKeepsDepthEdges) {
  // Left half at 1 m, right half at 1.5 m, both with 5 mm Gaussian noise.
  const int w = 128, h = 96;
  RgbdFrame f = flat_frame(w, h, 1.0f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f.depth_m(x, y) = (x < w / 2 ? 1.0f : 1.5f) + noise(rng);
  PreprocessOptions o;
  o.bilateral_radius_px = 3;
  PreprocessedFrame out;
  preprocess(f, o, out);
  const double before = rms_about(out.depth_m, 1.0f, 4, w / 2 - 4, 4, h - 4);
  const double after = rms_about(out.depth_filtered_m, 1.0f, 4, w / 2 - 4, 4, h - 4);
  EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
  // No mixing across the 0.5 m edge: every pixel stays within 2 cm of its side.
  for (int y = 0; y < h; ++y)
    for (int x = w / 2 - 2; x < w / 2 + 2; ++x)
      EXPECT_NEAR(out.depth_filtered_m(x, y), x < w / 2 ? 1.0f : 1.5f, 0.02f) << x << "," << y;
}

TEST(Preprocess, HolesStayHolesAndDoNotPullNeighbours) {
  RgbdFrame f = flat_frame(32, 32, 1.2f);
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) f.depth_m(x, y) = 0.0f;
  PreprocessedFrame out;
  preprocess(f, PreprocessOptions{}, out);
  EXPECT_EQ(out.depth_filtered_m(15, 15), 0.0f);
  EXPECT_FLOAT_EQ(out.depth_filtered_m(9, 15), 1.2f);
}

// Eq. (2) of Newcombe 2011 written out plainly, in double: Gaussian space
// weight, biweight range weight with sigma_r(z) = sigma_r0 max(z^2, 0.25),
// taps outside the image or invalid skipped, invalid centres stay invalid.
ImageF reference_bilateral(const ImageF& d, int r, double sigma_s, double sigma_r0) {
  ImageF out(d.width(), d.height(), 0.0f);
  for (int y = 0; y < d.height(); ++y)
    for (int x = 0; x < d.width(); ++x) {
      const double z = d(x, y);
      if (z <= 0.0) continue;
      const double sr = sigma_r0 * std::max(z * z, 0.25);
      double sum = 0.0, wsum = 0.0;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= d.width() || yy >= d.height() || d(xx, yy) <= 0.0f) continue;
          const double q = d(xx, yy), t = 1.0 - (q - z) * (q - z) / (4.0 * sr * sr);
          const double w = std::exp(-(dx * dx + dy * dy) / (sigma_s * sigma_s)) * (t > 0.0 ? t * t : 0.0);
          sum += w * q;
          wsum += w;
        }
      out(x, y) = static_cast<float>(sum / wsum);
    }
  return out;
}

// Random depth: two slanted planes with a step between them, noise, scattered
// holes, a hole block, out-of-range and NaN readings.
RgbdFrame random_depth_frame(int w, int h, unsigned seed) {
  RgbdFrame f = flat_frame(w, h, 1.0f);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float z = (x + y / 3 < w / 2 ? 0.8f + 0.002f * x : 1.9f - 0.001f * y) + noise(rng);
      const float p = u(rng);
      if (p < 0.08f) z = 0.0f;
      else if (p < 0.09f) z = 5.0f;
      else if (p < 0.095f) z = std::numeric_limits<float>::quiet_NaN();
      f.depth_m(x, y) = z;
    }
  for (int y = h / 3; y < h / 3 + 9; ++y)
    for (int x = w / 4; x < w / 4 + 13; ++x) f.depth_m(x, y) = 0.0f;
  return f;
}

// The vectorised interior path and the border path both match eq. (2), at
// 640x480 (radius 2) and below 400 px (radius 1).
TEST(Preprocess, BilateralFilterMatchesReferenceImplementation) {
  for (const auto& [w, h, seed] : {std::tuple{640, 480, 7u}, std::tuple{200, 150, 8u}}) {
    const RgbdFrame f = random_depth_frame(w, h, seed);
    const PreprocessOptions o;
    PreprocessedFrame out;
    preprocess(f, o, out);
    const bool small = w < 400;
    const ImageF ref = reference_bilateral(out.depth_m, small ? 1 : 2, small ? 2.25 : 4.5, o.sigma_range_m);
    int valid = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float raw = f.depth_m(x, y);
        const bool in_range = raw >= 0.1f && raw <= 3.0f;
        ASSERT_EQ(out.depth_m(x, y), in_range ? raw : 0.0f) << x << "," << y;
        ASSERT_NEAR(out.depth_filtered_m(x, y), ref(x, y), 2e-6f) << w << "x" << h << " at " << x << "," << y;
        valid += out.depth_filtered_m(x, y) > 0.0f;
      }
    EXPECT_GT(valid, w * h / 2);
  }
}

// Bit for bit, every pixel equals the per-pixel path (bilateral_pixel, the
// border's): the interior's vectorised runs (SSE2 or AVX2, whichever this
// CPU runs) add the same products in the same order.
TEST(Preprocess, BilateralInteriorEqualsThePerPixelPathExactly) {
  const int w = 640, h = 480, r = 2;
  const RgbdFrame f = random_depth_frame(w, h, 11u);
  const PreprocessOptions o;
  PreprocessedFrame out;
  preprocess(f, o, out);
  std::vector<float> space_w;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      space_w.push_back(static_cast<float>(std::exp(-(dx * dx + dy * dy) / (o.sigma_space_px * o.sigma_space_px))));
  const float s0 = static_cast<float>(o.sigma_range_m);
  int valid = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float c = out.depth_m(x, y);
      const float expected = detail::bilateral_pixel(c, x, w, r, space_w.data(), detail::inv_sigma_range2(c, s0),
                                                     [&](int dy) {
                                                       const int yy = y + dy;
                                                       return yy < 0 || yy >= h ? nullptr : out.depth_m.row(yy) + x;
                                                     });
      ASSERT_EQ(out.depth_filtered_m(x, y), expected) << x << "," << y;
      valid += expected > 0.0f;
    }
  EXPECT_GT(valid, w * h / 2);
}

TEST(Preprocess, OptionsAreChecked) {
  PreprocessOptions o;
  o.depth_max_m = 0.05;
  EXPECT_THROW(o.check(), InvalidArgument);
  o = {};
  o.sigma_range_m = 0.0;
  EXPECT_THROW(o.check(), InvalidArgument);
  RgbdFrame f = flat_frame(8, 8, 1.0f);
  f.color.resize(4, 4);
  PreprocessedFrame out;
  EXPECT_THROW(preprocess(f, PreprocessOptions{}, out), InvalidArgument);
}

}  // namespace
}  // namespace objscan::tracking
