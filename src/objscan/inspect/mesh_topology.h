// The shape of a mesh as a graph: how many pieces, how much area, where it
// is open. A reconstruction that fell apart (floating pieces), or whose
// surface is riddled with holes, shows here without any ground truth.
#pragma once

#include <cstddef>

#include "objscan/core/geometry.h"

namespace objscan::inspect {

struct MeshTopology {
  std::size_t vertices = 0, triangles = 0;
  double area_m2 = 0.0;                    // total triangle area
  std::size_t components = 0;              // connected by shared vertices (isolated vertices not counted)
  std::size_t significant_components = 0;  // with at least min_component_share of the area
  double largest_component_share = 0.0;    // area of the largest / total area (0 for an empty mesh)
  std::size_t boundary_edges = 0;          // edges of one triangle only
  std::size_t boundary_loops = 0;          // closed chains of boundary edges
  // Boundary loops other than the longest of each component (its rim: a
  // scanned object on a table is an open surface with one outer border).
  std::size_t holes = 0;
  double boundary_length_m = 0.0;  // all boundary edges
  double hole_perimeter_m = 0.0;   // the holes' edges
};

// Components by union-find over the triangles' vertices; boundary edges by
// sorting the triangles' edges; loops by following boundary edges in the
// direction their triangle gives them. Parallel where it pays (TBB sort).
MeshTopology measure_topology(const TriangleMesh& mesh, double min_component_share = 0.01);

}  // namespace objscan::inspect
