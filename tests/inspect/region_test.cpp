#include "objscan/inspect/region.h"

#include <numbers>

#include <gtest/gtest.h>

#include "mesh_fixtures.h"
#include "objscan/synth/path.h"

namespace objscan::inspect {
namespace {

// Cameras on a circle of radius r at height h, each looking at `target` (or outward, away from the centre).
Trajectory circle(double r, double h, const Eigen::Vector3d& target, bool outward = false) {
  Trajectory t;
  for (int k = 0; k < 36; ++k) {
    const double a = 2 * std::numbers::pi * k / 36;
    const Eigen::Vector3d eye(r * std::cos(a), r * std::sin(a), h);
    const Eigen::Vector3d look = outward ? Eigen::Vector3d(eye + (eye - Eigen::Vector3d(0, 0, h))) : target;
    t.push_back({double(k), k, synth::look_at(eye, look)});
  }
  return t;
}

TEST(Region, AnOrbitMeetsAtItsObject) {
  const Eigen::Vector3d target(0.1, -0.2, 0.3);
  const Region r = object_region(circle(1.0, 0.9, target), 0.75);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.centre.cast<double>() - target).norm(), 1e-6);
  const double distance = std::hypot(1.0, 0.6) /* about */;
  EXPECT_NEAR(r.radius_m, 0.75 * (Eigen::Vector3d(1, 0, 0.9) - target).norm(), 0.2 * distance);
  EXPECT_TRUE(r.contains(target.cast<float>()));
  EXPECT_FALSE(r.contains(Eigen::Vector3f(3, 0, 0)));
}

TEST(Region, CamerasLookingOutOfARoomHaveNone) {
  const Region r = object_region(circle(0.5, 1.5, Eigen::Vector3d::Zero(), true), 0.75);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.radius_m, 0.0f);
  EXPECT_TRUE(r.contains(Eigen::Vector3f(100, 0, 0)));  // everything: no region
  EXPECT_EQ(object_region(Trajectory{}, 0.75).radius_m, 0.0f);
}

TEST(Region, CropKeepsTrianglesInside) {
  const TriangleMesh m = testing::grid(20, 0.1f);  // 2 m x 2 m from the origin
  Region r;
  r.centre = Eigen::Vector3f(1, 1, 0);
  r.radius_m = 0.5f;
  const TriangleMesh c = crop(m, r);
  EXPECT_GT(c.triangles.size(), 0u);
  EXPECT_LT(c.triangles.size(), m.triangles.size() / 4);
  for (const auto& v : c.vertices) EXPECT_LE((v - r.centre).norm(), 0.5f + 1e-6f);
  for (const auto& t : c.triangles) EXPECT_LT(t.maxCoeff(), static_cast<int>(c.vertices.size()));
  EXPECT_EQ(c.normals.size(), c.vertices.size());
}

}  // namespace
}  // namespace objscan::inspect
