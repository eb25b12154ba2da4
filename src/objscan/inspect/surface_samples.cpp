#include "objscan/inspect/surface_samples.h"

#include <cmath>

namespace objscan::inspect {

std::vector<std::uint32_t> sample_vertices(const TriangleMesh& mesh, std::size_t max_samples) {
  std::vector<std::uint32_t> out;
  const std::size_t n = mesh.vertices.size();
  if (n == 0 || max_samples == 0) return out;
  const std::size_t stride = (n + max_samples - 1) / max_samples;
  const bool normals = mesh.has_normals();
  for (std::size_t i = 0; i < n; i += stride) {
    if (normals && !(std::abs(mesh.normals[i].squaredNorm() - 1.0f) < 0.1f)) continue;
    out.push_back(static_cast<std::uint32_t>(i));
  }
  return out;
}

}  // namespace objscan::inspect
