// The per-pixel planes of a depth image of a plane are that plane.
#include "objscan/tsdf/pixel_prep.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "analytic_scene.h"
#include "objscan/tsdf/cpu_features.h"
#include "objscan/tsdf/voxel_math.h"

namespace objscan::tsdf {
namespace {

TEST(PixelPrep, PlanesOfATiltedPlaneAreThatPlane) {
  const PinholeCamera cam = testing::test_camera();
  // The floor z = 0 seen from 0.9 m up at 50 degrees.
  testing::AnalyticScene floor;
  floor.floor_z = 0.0;
  const Pose pose = testing::look_at(Eigen::Vector3d(0.3, -0.8, 0.9), Eigen::Vector3d(0, 0, 0));
  const RgbdFrame f = floor.render(cam, pose);
  detail::PixelPrep prep;
  prep.compute(f.depth_m, f.color, cam, {true, false, 0.04f, 0.1f, 3.0f});
  // The plane in the camera frame: n_c . p + e_c = 0 with n_c toward the camera.
  const Eigen::Vector3d n_c = pose.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double e_c = -n_c.dot(pose.inverse() * Eigen::Vector3d::Zero());
  double worst_n = 0, worst_sdf = 0;
  int checked = 0;
  for (int y = 1; y + 1 < cam.height; ++y)
    for (int x = 1; x + 1 < cam.width; ++x) {
      if (f.depth_m(x, y) <= 0 || f.depth_m(x, y) > 3.0f) continue;
      const detail::PixelPlane& p = prep.planes()[static_cast<std::size_t>(y) * cam.width + x];
      const Rgb8 c = f.color(x, y);  // the colour rides along, 0x00BBGGRR
      ASSERT_EQ(p.rgbx, c.r | (std::uint32_t{c.g} << 8) | (std::uint32_t{c.b} << 16)) << x << ", " << y;
      const Eigen::Vector3d m(math::unpack_normal(p.normal, 0), math::unpack_normal(p.normal, 1),
                              math::unpack_normal(p.normal, 2));
      worst_n = std::max(worst_n, (m - n_c).norm());
      // Points up to sdf_trunc in front of and behind the pixel's surface point.
      const Eigen::Vector3d s = cam.unproject<double>(x, y, f.depth_m(x, y));
      for (const double off : {-0.04, -0.01, 0.01, 0.04}) {
        const Eigen::Vector3d q = s + off * n_c;
        worst_sdf = std::max(worst_sdf, std::abs(m.dot(q) + p.e - (n_c.dot(q) + e_c)));
      }
      ++checked;
    }
  ASSERT_GT(checked, 10000);
  EXPECT_LT(worst_n, 3e-3);     // 10-bit components
  EXPECT_LT(worst_sdf, 2e-4);   // metres: a thirtieth of a voxel
}

// A depth image with everything the planes must cope with: a ball's contour
// over the floor, noise, holes (0, NaN), depths out of range and jumps.
ImageF rough_depth(const PinholeCamera& cam, int width) {
  const testing::AnalyticScene scene = testing::ball_on_floor();
  const RgbdFrame f = scene.render(cam, testing::look_at(Eigen::Vector3d(0.5, -0.6, 0.5), Eigen::Vector3d(0, 0, 0.1)));
  ImageF d(width, cam.height);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  std::uniform_int_distribution<int> pick(0, 99);
  for (int y = 0; y < d.height(); ++y)
    for (int x = 0; x < width; ++x) {
      float v = f.depth_m(std::min(x, cam.width - 1), y) + noise(rng);
      const int k = pick(rng);
      if (k == 0) v = 0.0f;
      if (k == 1) v = std::numeric_limits<float>::quiet_NaN();
      if (k == 2) v = 3.5f;                                // beyond depth_max
      if (k == 3) v *= 1.15f;                              // across an edge
      if (k == 4) v = 0.05f;                               // nearer than depth_min
      d(x, y) = v;
    }
  return d;
}

// Random colours of that size.
ImageRgb8 random_color(int width, int height) {
  ImageRgb8 c(width, height);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      c(x, y) = Rgb8{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                     static_cast<std::uint8_t>(byte(rng))};
  return c;
}

TEST(PixelPrep, Avx2PathMatchesThePortableLoopBitForBit) {
  if (!detail::cpu_has_avx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  const PinholeCamera cam = testing::test_camera();
  int estimated = 0;
  for (const int width : {cam.width, cam.width - 3, 17, 9}) {  // widths off the 8-pixel grid too
    const ImageF depth = rough_depth(cam, width);
    const ImageRgb8 colors[2] = {ImageRgb8(), random_color(width, cam.height)};
    PinholeCamera c = cam;
    c.width = width;
    for (const bool point_to_plane : {true, false})
      for (const bool contours : {true, false}) {
        const ImageRgb8& color = colors[point_to_plane];  // with and without colour
        detail::PixelPrepOptions o{point_to_plane, contours, 0.04f, 0.1f, 3.0f};
        detail::PixelPrep fast, portable;
        fast.compute(depth, color, c, o);
        o.use_avx2 = false;
        portable.compute(depth, color, c, o);
        ASSERT_EQ(fast.planes().size(), portable.planes().size());
        for (std::size_t i = 0; i < fast.planes().size(); ++i) {
          const detail::PixelPlane &a = fast.planes()[i], &b = portable.planes()[i];
          ASSERT_EQ(std::memcmp(&a.e, &b.e, sizeof a.e), 0) << "width " << width << " pixel " << i << ": e " << a.e
                                                            << " vs " << b.e;
          ASSERT_EQ(a.normal, b.normal) << "width " << width << " pixel " << i;
          ASSERT_EQ(a.rgbx, b.rgbx) << "width " << width << " pixel " << i;
          if (!color.empty()) {
            ASSERT_EQ(b.rgbx, detail::pack_rgbx(color(static_cast<int>(i) % width, static_cast<int>(i) / width)))
                << "pixel " << i;
          }
          estimated += point_to_plane && b.normal != math::pack_normal(0.0f, 0.0f, -1.0f);
        }
      }
  }
  EXPECT_GT(estimated, 50000);  // the planes were estimated, not all projective
}

TEST(PixelPrep, PackedNormalsRoundTrip) {
  for (const Eigen::Vector3f& n : {Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(0.6f, -0.8f, 0.0f),
                                  Eigen::Vector3f(-0.48f, 0.6f, -0.64f)}) {
    const std::uint32_t w = math::pack_normal(n.x(), n.y(), n.z());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(math::unpack_normal(w, k), n[k], 1.0f / 1022.0f);
  }
  EXPECT_EQ(math::unpack_normal(math::pack_normal(0, 0, -1), 2), -1.0f);
}

}  // namespace
}  // namespace objscan::tsdf
