// Small meshes with known answers for the inspect tests.
#pragma once

#include <Eigen/Core>

#include "objscan/core/geometry.h"

namespace objscan::inspect::testing {

// An axis-aligned cube of edge `size` at `origin` (its lowest corner), closed, outward normals.
inline TriangleMesh cube(float size = 1.0f, const Eigen::Vector3f& origin = Eigen::Vector3f::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3f c(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1));
    m.vertices.push_back(origin + size * c);
    m.normals.push_back((c - Eigen::Vector3f::Constant(0.5f)).normalized());
  }
  // Two triangles per face, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

// A square grid of n x n cells of `cell` metres in the plane z = z0, normal
// (0, 0, normal_z), cells where skip(i, j) is true left out.
template <typename Skip>
TriangleMesh grid(int n, float cell, float z0, float normal_z, Skip skip) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.vertices.emplace_back(float(i) * cell, float(j) * cell, z0);
      m.normals.emplace_back(0.0f, 0.0f, normal_z);
    }
  const auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (skip(i, j)) continue;
      m.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return m;
}

inline TriangleMesh grid(int n, float cell, float z0 = 0.0f, float normal_z = 1.0f) {
  return grid(n, cell, z0, normal_z, [](int, int) { return false; });
}

// The two meshes as one.
inline TriangleMesh merged(TriangleMesh a, const TriangleMesh& b) {
  const auto offset = static_cast<int>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  a.colors.insert(a.colors.end(), b.colors.begin(), b.colors.end());
  for (const Eigen::Vector3i& t : b.triangles) a.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  return a;
}

}  // namespace objscan::inspect::testing
