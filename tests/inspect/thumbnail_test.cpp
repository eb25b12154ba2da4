#include "objscan/inspect/thumbnail.h"

#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "objscan/inspect/rasterize.h"
#include "objscan/inspect/surface_samples.h"
#include "objscan/synth/path.h"

namespace objscan::inspect {
namespace {

using testing::cube;
using testing::grid;

TriangleMesh coloured(TriangleMesh m, Rgb8 c) {
  m.colors.assign(m.vertices.size(), c);
  return m;
}

PinholeCamera square(int size) {
  PinholeCamera c;
  c.width = c.height = size;
  c.fx = c.fy = size;
  c.cx = c.cy = size / 2.0 - 0.5;
  return c;
}

TEST(Rasterize, FacingSquareIsItsColourLitByTheHeadlight) {
  // A 20 cm red square at z = 0 seen from 1 m straight above (camera z axis pointing down).
  TriangleMesh m = coloured(grid(4, 0.05f), {200, 40, 40});
  for (auto& v : m.vertices) v -= Eigen::Vector3f(0.1f, 0.1f, 0.0f);
  Pose down = Pose::Identity();
  down.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  down.translation() = Eigen::Vector3d(0, 0, 1);
  ImageRgb8 img;
  RasterOptions o;
  const std::size_t covered = rasterize(m, square(64), down, img, o);
  // The square spans fx * 0.2 / 1 = 12.8 px: about 164 pixels.
  EXPECT_NEAR(double(covered), 12.8 * 12.8, 30.0);
  const Rgb8 centre = img(32, 32);
  EXPECT_GT(centre.r, 150);
  EXPECT_LT(centre.g, 60);
  EXPECT_GT(centre.r, 4 * centre.g);
  EXPECT_EQ(img(2, 2), o.background);
}

TEST(Rasterize, NearerSurfaceHidesFartherOne) {
  // A green square 10 cm in front of a larger blue one: the centre is green, the edge blue.
  TriangleMesh far = coloured(grid(8, 0.05f), {30, 30, 220});
  for (auto& v : far.vertices) v -= Eigen::Vector3f(0.2f, 0.2f, 0.0f);
  TriangleMesh near = coloured(grid(2, 0.05f, 0.1f), {30, 220, 30});
  for (auto& v : near.vertices) v -= Eigen::Vector3f(0.05f, 0.05f, 0.0f);
  const TriangleMesh m = testing::merged(far, near);
  Pose down = Pose::Identity();
  down.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  down.translation() = Eigen::Vector3d(0, 0, 1);
  ImageRgb8 img;
  rasterize(m, square(64), down, img);
  EXPECT_GT(img(32, 32).g, 2 * img(32, 32).b);
  EXPECT_GT(img(32, 42).b, 2 * img(32, 42).g);  // the far square spans rows 19-45, the near one 28-36
}

TEST(Rasterize, GrazingSurfaceIsDarkerThanFacingOne) {
  // The same square tilted 70 degrees away from the camera is shaded darker.
  TriangleMesh flat = coloured(grid(4, 0.05f), {200, 200, 200});
  for (auto& v : flat.vertices) v -= Eigen::Vector3f(0.1f, 0.1f, 0.0f);
  TriangleMesh tilted = flat;
  const Eigen::Matrix3f R =
      Eigen::AngleAxisf(70.0f * 3.14159265f / 180.0f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  for (auto& v : tilted.vertices) v = R * v;
  for (auto& n : tilted.normals) n = R * n;
  Pose down = Pose::Identity();
  down.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  down.translation() = Eigen::Vector3d(0, 0, 1);
  RasterOptions o;
  o.key_light = 0.0;
  ImageRgb8 a, b;
  rasterize(flat, square(64), down, a, o);
  rasterize(tilted, square(64), down, b, o);
  EXPECT_GT(int(a(32, 32).r), int(b(32, 32).r) + 40);
}

TEST(Thumbnail, ViewFramesWhatTheBestPoseSaw) {
  // A 30 cm cube on a 1 m floor seen from an orbit: the thumbnail looks at the cube's side of the scene.
  TriangleMesh floor = grid(100, 0.01f);
  for (auto& v : floor.vertices) v -= Eigen::Vector3f(0.5f, 0.5f, 0.0f);
  const TriangleMesh m =
      coloured(testing::merged(floor, cube(0.3f, Eigen::Vector3f(-0.15f, -0.15f, 0.0f))), {180, 120, 60});
  Trajectory t;
  for (int k = 0; k < 8; ++k) {
    const double a = k * 0.785;
    t.push_back(
        {double(k), k, synth::look_at(Eigen::Vector3d(std::cos(a), std::sin(a), 0.8), Eigen::Vector3d(0, 0, 0.15))});
  }
  const auto samples = sample_vertices(m, 20000);
  const Coverage cov = measure_coverage(m, samples, t, PinholeCamera::primesense());
  ASSERT_GE(cov.best_view, 0);
  ThumbnailOptions o;
  const ThumbnailView view = choose_view(m, samples, t, cov.best_view, PinholeCamera::primesense(), {}, o);
  EXPECT_EQ(view.from_pose, cov.best_view);
  EXPECT_LT(view.target.head<2>().norm(), 0.3f);  // near the middle of the scene
  const ImageRgb8 img = render_thumbnail(m, view, o);
  ASSERT_EQ(img.width(), 256);
  ASSERT_EQ(img.height(), 256);
  // The centre shows the (coloured, shaded) scene; the image has several shades.
  const Rgb8 c = img(128, 128);
  EXPECT_NE(c, o.raster.background);
  EXPECT_GT(c.r, c.b);
  int darkest = 255, brightest = 0;
  for (int y = 64; y < 192; ++y)
    for (int x = 64; x < 192; ++x)
      darkest = std::min<int>(darkest, img(x, y).r), brightest = std::max<int>(brightest, img(x, y).r);
  EXPECT_GT(brightest - darkest, 30);
}

}  // namespace
}  // namespace objscan::inspect
