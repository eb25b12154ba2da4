#include "objscan/inspect/mesh_topology.h"

#include <gtest/gtest.h>

#include "mesh_fixtures.h"

namespace objscan::inspect {
namespace {

using testing::cube;
using testing::grid;
using testing::merged;

TEST(MeshTopology, ClosedCubeIsOnePieceWithoutBoundary) {
  const MeshTopology t = measure_topology(cube(2.0f));
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.significant_components, 1u);
  EXPECT_NEAR(t.area_m2, 24.0, 1e-9);
  EXPECT_DOUBLE_EQ(t.largest_component_share, 1.0);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.boundary_loops, 0u);
  EXPECT_EQ(t.holes, 0u);
}

TEST(MeshTopology, OpenBoxHasOneRimAndNoHole) {
  TriangleMesh m = cube(1.0f);
  m.triangles.erase(m.triangles.begin() + 2, m.triangles.begin() + 4);  // the face z = 1
  const MeshTopology t = measure_topology(m);
  EXPECT_EQ(t.boundary_edges, 4u);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_EQ(t.holes, 0u);
  EXPECT_NEAR(t.boundary_length_m, 4.0, 1e-6);
  EXPECT_NEAR(t.area_m2, 5.0, 1e-9);
}

TEST(MeshTopology, PlaneWithAHoleCountsTheHoleNotTheRim) {
  // 10 x 10 cells of 1 cm, the 2 x 2 cells in the middle removed.
  const TriangleMesh m = grid(10, 0.01f, 0.0f, 1.0f, [](int i, int j) { return i >= 4 && i < 6 && j >= 4 && j < 6; });
  const MeshTopology t = measure_topology(m);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.boundary_loops, 2u);
  EXPECT_EQ(t.holes, 1u);
  EXPECT_NEAR(t.hole_perimeter_m, 0.08, 1e-6);
  EXPECT_NEAR(t.boundary_length_m, 0.48, 1e-6);
  EXPECT_NEAR(t.area_m2, 0.0096, 1e-8);
}

TEST(MeshTopology, SmallFloatingPieceIsAComponentButNotSignificant) {
  const TriangleMesh m = merged(cube(1.0f), cube(0.09f, Eigen::Vector3f(3, 0, 0)));
  const MeshTopology t = measure_topology(m, 0.01);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.significant_components, 1u);  // 6 * 0.0081 / 6.0486 < 1%
  EXPECT_NEAR(t.largest_component_share, 6.0 / (6.0 + 6 * 0.0081), 1e-6);
}

TEST(MeshTopology, TwoEqualPiecesShareTheArea) {
  const TriangleMesh m = merged(cube(1.0f), cube(1.0f, Eigen::Vector3f(5, 0, 0)));
  const MeshTopology t = measure_topology(m);
  EXPECT_EQ(t.significant_components, 2u);
  EXPECT_NEAR(t.largest_component_share, 0.5, 1e-9);
}

TEST(MeshTopology, EmptyMesh) {
  const MeshTopology t = measure_topology(TriangleMesh{});
  EXPECT_EQ(t.components, 0u);
  EXPECT_EQ(t.largest_component_share, 0.0);
}

}  // namespace
}  // namespace objscan::inspect
