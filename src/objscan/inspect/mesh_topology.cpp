#include "objscan/inspect/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/parallel_sort.h>

namespace objscan::inspect {

namespace {

// Union-find with path halving.
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// A triangle's edge, directed as the triangle lists it.
struct HalfEdge {
  std::uint64_t key = 0;  // the undirected edge: min << 32 | max
  std::uint32_t from = 0, to = 0;
};

double triangle_area(const TriangleMesh& m, const Eigen::Vector3i& t) {
  const Eigen::Vector3f& a = m.vertices[static_cast<std::size_t>(t[0])];
  return 0.5 * double((m.vertices[static_cast<std::size_t>(t[1])] - a)
                          .cross(m.vertices[static_cast<std::size_t>(t[2])] - a)
                          .norm());
}

// The edges used by one triangle only, in their triangle's direction.
std::vector<HalfEdge> boundary_half_edges(const TriangleMesh& m) {
  std::vector<HalfEdge> edges;
  edges.reserve(3 * m.triangles.size());
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]), b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      if (a == b) continue;
      edges.push_back({std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), a, b});
    }
  tbb::parallel_sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.from < y.from;
  });
  std::vector<HalfEdge> boundary;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].key == edges[i].key) ++j;
    if (j - i == 1) boundary.push_back(edges[i]);
    i = j;
  }
  return boundary;
}

// Follows boundary half-edges into loops; returns each loop's length and component root.
struct Loop {
  double length_m = 0.0;
  std::uint32_t component = 0;
};
std::vector<Loop> boundary_loops(const TriangleMesh& m, std::vector<HalfEdge> boundary, DisjointSets& sets) {
  std::sort(boundary.begin(), boundary.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.from != y.from ? x.from < y.from : x.to < y.to; });
  std::vector<bool> used(boundary.size(), false);
  // The first unused half-edge leaving vertex v, or boundary.size().
  const auto leaving = [&](std::uint32_t v) {
    auto it = std::lower_bound(boundary.begin(), boundary.end(), v,
                               [](const HalfEdge& e, std::uint32_t x) { return e.from < x; });
    for (; it != boundary.end() && it->from == v; ++it)
      if (!used[static_cast<std::size_t>(it - boundary.begin())])
        return static_cast<std::size_t>(it - boundary.begin());
    return boundary.size();
  };
  std::vector<Loop> loops;
  for (std::size_t s = 0; s < boundary.size(); ++s) {
    if (used[s]) continue;
    Loop loop{0.0, sets.find(boundary[s].from)};
    const std::uint32_t start = boundary[s].from;
    for (std::size_t e = s; e < boundary.size();) {
      used[e] = true;
      loop.length_m += double((m.vertices[boundary[e].to] - m.vertices[boundary[e].from]).norm());
      if (boundary[e].to == start) break;
      e = leaving(boundary[e].to);
    }
    loops.push_back(loop);
  }
  return loops;
}

}  // namespace

MeshTopology measure_topology(const TriangleMesh& m, double min_component_share) {
  MeshTopology out;
  out.vertices = m.vertices.size();
  out.triangles = m.triangles.size();
  if (m.triangles.empty()) return out;
  DisjointSets sets(m.vertices.size());
  for (const Eigen::Vector3i& t : m.triangles) {
    sets.unite(static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]));
    sets.unite(static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[2]));
  }
  std::vector<double> area(m.vertices.size(), 0.0);  // per component root
  for (const Eigen::Vector3i& t : m.triangles) {
    const double a = triangle_area(m, t);
    area[sets.find(static_cast<std::uint32_t>(t[0]))] += a;
    out.area_m2 += a;
  }
  std::vector<bool> has_triangle(m.vertices.size(), false);
  for (const Eigen::Vector3i& t : m.triangles) has_triangle[sets.find(static_cast<std::uint32_t>(t[0]))] = true;
  double largest = 0.0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    if (!has_triangle[v] || sets.find(static_cast<std::uint32_t>(v)) != v) continue;
    ++out.components;
    if (out.area_m2 > 0 && area[v] >= min_component_share * out.area_m2) ++out.significant_components;
    largest = std::max(largest, area[v]);
  }
  out.largest_component_share = out.area_m2 > 0 ? largest / out.area_m2 : 0.0;

  const std::vector<HalfEdge> boundary = boundary_half_edges(m);
  out.boundary_edges = boundary.size();
  const std::vector<Loop> loops = boundary_loops(m, boundary, sets);
  out.boundary_loops = loops.size();
  std::vector<double> rim(m.vertices.size(), -1.0);  // the longest loop per component (-1: none)
  for (const Loop& l : loops) {
    out.boundary_length_m += l.length_m;
    rim[l.component] = std::max(rim[l.component], l.length_m);
  }
  double rims = 0.0;
  std::size_t rim_count = 0;
  for (const double r : rim)
    if (r >= 0.0) rims += r, ++rim_count;
  out.holes = loops.size() - rim_count;
  out.hole_perimeter_m = out.boundary_length_m - rims;
  return out;
}

}  // namespace objscan::inspect
