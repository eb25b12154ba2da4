#include "objscan/inspect/coverage.h"

#include <numbers>

#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "objscan/inspect/surface_samples.h"
#include "objscan/synth/path.h"

namespace objscan::inspect {
namespace {

using testing::grid;
using testing::merged;

// A 40 x 40 cm floor patch (z = 0, normal up) around the origin.
TriangleMesh patch(float z = 0.0f) {
  TriangleMesh m = grid(80, 0.005f, z, 1.0f);
  for (auto& v : m.vertices) v += Eigen::Vector3f(-0.2f, -0.2f, 0.0f);
  return m;
}

// Cameras 1 m from the origin at `elevation_deg`, around it at the given azimuths, looking at it.
Trajectory ring(std::initializer_list<double> azimuths_deg, double elevation_deg = 60.0) {
  Trajectory t;
  std::int64_t k = 0;
  for (const double az : azimuths_deg) {
    const double a = az * std::numbers::pi / 180.0, e = elevation_deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d eye(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
    t.push_back({double(k), k, synth::look_at(eye, Eigen::Vector3d::Zero())});
    ++k;
  }
  return t;
}

TEST(Coverage, OneDirectionIsNotEnough) {
  const TriangleMesh m = patch();
  const auto s = sample_vertices(m, 4000);
  const Coverage c = measure_coverage(m, s, ring({0.0}), PinholeCamera::primesense());
  EXPECT_GT(c.seen, s.size() * 9 / 10);
  EXPECT_EQ(c.covered, 0u);
  EXPECT_EQ(c.best_view, 0);
}

TEST(Coverage, ThreeSeparateDirectionsCover) {
  const TriangleMesh m = patch();
  const auto s = sample_vertices(m, 4000);
  const Coverage c = measure_coverage(m, s, ring({0.0, 120.0, 240.0}), PinholeCamera::primesense());
  EXPECT_GT(c.share(), 0.9);
  // Three views 10 degrees apart count as one direction.
  const Coverage near = measure_coverage(m, s, ring({0.0, 5.0, 10.0}), PinholeCamera::primesense());
  EXPECT_EQ(near.covered, 0u);
}

TEST(Coverage, HiddenSurfaceIsNotSeen) {
  // A floor under a larger lid 10 cm above it: the lid hides the floor from above.
  TriangleMesh lid = grid(120, 0.005f, 0.1f, 1.0f);
  for (auto& v : lid.vertices) v += Eigen::Vector3f(-0.3f, -0.3f, 0.0f);
  const TriangleMesh floor = patch();
  const TriangleMesh m = merged(floor, lid);
  const auto s = sample_vertices(m, 20000);
  const std::vector<std::uint32_t> visible =
      visible_samples(m, s, ring({0.0}, 80.0)[0].world_from_camera, PinholeCamera::primesense(), CoverageOptions{});
  std::size_t floor_seen = 0, lid_seen = 0;
  for (const std::uint32_t i : visible) (s[i] < floor.vertices.size() ? floor_seen : lid_seen)++;
  EXPECT_GT(lid_seen, 1000u);
  EXPECT_LT(floor_seen, lid_seen / 50);
}

}  // namespace
}  // namespace objscan::inspect
