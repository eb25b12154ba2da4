#include "objscan/inspect/ghosting.h"

#include <cmath>

#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/registration/kdtree.h"

namespace objscan::inspect {

void GhostingOptions::check() const {
  require(std::isfinite(min_offset_m) && min_offset_m > 0, "ghosting min_offset_m must be > 0, got {}", min_offset_m);
  require(std::isfinite(max_offset_m) && max_offset_m >= min_offset_m,
          "ghosting max_offset_m must be >= min_offset_m, got {}", max_offset_m);
  require(std::isfinite(probe_step_m) && probe_step_m > 0, "ghosting probe_step_m must be > 0, got {}", probe_step_m);
  require(std::isfinite(max_lateral_m) && max_lateral_m > 0, "ghosting max_lateral_m must be > 0, got {}",
          max_lateral_m);
  require(min_normal_cos >= -1 && min_normal_cos <= 1, "ghosting min_normal_cos must be in [-1, 1], got {}",
          min_normal_cos);
}

namespace {

// Whether a second sheet lies along vertex v's normal line.
bool doubled(const TriangleMesh& m, const registration::KdTree& tree, std::uint32_t v, const GhostingOptions& o) {
  const Eigen::Vector3f p = m.vertices[v], n = m.normals[v];
  const auto lateral = static_cast<float>(o.max_lateral_m);
  for (double t = o.min_offset_m; t <= o.max_offset_m + 1e-9; t += o.probe_step_m)
    for (const float side : {-1.0f, 1.0f}) {
      float d2 = 0.0f;
      const int q = tree.nearest(p + side * static_cast<float>(t) * n, lateral, &d2);
      if (q < 0) continue;
      const auto k = static_cast<std::size_t>(q);
      // On the other sheet, not on this one curving away: far along the normal, facing the same way.
      const double along = std::abs(double((m.vertices[k] - p).dot(n)));
      if (along >= o.min_offset_m - o.max_lateral_m && double(m.normals[k].dot(n)) >= o.min_normal_cos) return true;
    }
  return false;
}

}  // namespace

Ghosting measure_ghosting(const TriangleMesh& m, std::span<const std::uint32_t> samples, const GhostingOptions& o) {
  o.check();
  Ghosting g;
  if (!m.has_normals() || samples.empty()) return g;
  const registration::KdTree tree(m.vertices, 8);
  g.samples = samples.size();
  std::vector<std::uint8_t> is_doubled(samples.size(), 0);
  parallel_for(
      0, static_cast<std::ptrdiff_t>(samples.size()),
      [&](std::ptrdiff_t i) {
        const auto k = static_cast<std::size_t>(i);
        is_doubled[k] = doubled(m, tree, samples[k], o) ? 1 : 0;
      },
      256);
  for (std::size_t k = 0; k < samples.size(); ++k)
    if (is_doubled[k]) g.doubled_vertices.push_back(samples[k]);
  g.doubled = g.doubled_vertices.size();
  return g;
}

}  // namespace objscan::inspect
