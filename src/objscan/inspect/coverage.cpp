#include "objscan/inspect/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "objscan/core/error.h"
#include "objscan/core/image.h"
#include "objscan/core/parallel.h"

namespace objscan::inspect {

void CoverageOptions::check() const {
  require(max_views >= 1, "coverage max_views must be >= 1, got {}", max_views);
  require(max_view_angle_deg > 0 && max_view_angle_deg <= 90, "coverage max_view_angle_deg must be in (0, 90], got {}",
          max_view_angle_deg);
  require(std::isfinite(depth_min_m) && depth_min_m > 0 && depth_max_m > depth_min_m,
          "coverage depth range must satisfy 0 < depth_min_m < depth_max_m, got [{}, {}]", depth_min_m, depth_max_m);
  require(zbuffer_downscale >= 1, "coverage zbuffer_downscale must be >= 1, got {}", zbuffer_downscale);
  require(std::isfinite(occlusion_tolerance_m) && occlusion_tolerance_m >= 0,
          "coverage occlusion_tolerance_m must be >= 0, got {}", occlusion_tolerance_m);
  require(min_separation_deg > 0 && min_separation_deg < 180, "coverage min_separation_deg must be in (0, 180), got {}",
          min_separation_deg);
  require(min_directions >= 1 && min_directions <= 16, "coverage min_directions must be in [1, 16], got {}",
          min_directions);
}

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// A sample in one view: its z-buffer cell and depth, if it is in front and in the image.
struct Projected {
  int cell = -1;
  float depth = 0.0f;
};

Projected project(const Eigen::Vector3f& p_in_camera, const PinholeCamera& c, int zw, int zh, int down) {
  const float z = p_in_camera.z();
  if (!(z > 0.0f)) return {};
  const double u = c.fx * p_in_camera.x() / z + c.cx, v = c.fy * p_in_camera.y() / z + c.cy;
  if (!(u >= -0.5 && v >= -0.5 && u < c.width - 0.5 && v < c.height - 0.5)) return {};
  const int x = std::min(zw - 1, static_cast<int>((u + 0.5) / down)),
            y = std::min(zh - 1, static_cast<int>((v + 0.5) / down));
  return {y * zw + x, z};
}

}  // namespace

std::vector<std::uint32_t> visible_samples(const TriangleMesh& m, std::span<const std::uint32_t> samples,
                                           const Pose& world_from_camera, const PinholeCamera& c,
                                           const CoverageOptions& o) {
  const int down = o.zbuffer_downscale;
  const int zw = std::max(1, (c.width + down - 1) / down), zh = std::max(1, (c.height + down - 1) / down);
  const Eigen::Isometry3f camera_from_world = world_from_camera.inverse().cast<float>();
  const Eigen::Vector3f centre = world_from_camera.translation().cast<float>();
  const auto min_cos = static_cast<float>(std::cos(o.max_view_angle_deg * kDegree));
  std::vector<Projected> proj(samples.size());
  std::vector<float> zbuffer(static_cast<std::size_t>(zw * zh), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3f& p = m.vertices[samples[i]];
    Projected q = project(camera_from_world * p, c, zw, zh, down);
    if (q.cell < 0 || q.depth < o.depth_min_m || q.depth > o.depth_max_m) continue;
    float& z = zbuffer[static_cast<std::size_t>(q.cell)];
    z = std::min(z, q.depth);
    const Eigen::Vector3f to_camera = (centre - p).normalized();
    if (m.normals[samples[i]].dot(to_camera) >= min_cos) proj[i] = q;  // facing: a candidate
  }
  std::vector<std::uint32_t> out;
  const auto tolerance = static_cast<float>(o.occlusion_tolerance_m);
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (proj[i].cell >= 0 && proj[i].depth <= zbuffer[static_cast<std::size_t>(proj[i].cell)] + tolerance)
      out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

Coverage measure_coverage(const TriangleMesh& m, std::span<const std::uint32_t> samples, const Trajectory& trajectory,
                          const PinholeCamera& camera, const CoverageOptions& o) {
  o.check();
  Coverage out;
  if (!m.has_normals() || samples.empty() || trajectory.empty()) return out;
  out.samples = samples.size();
  const std::size_t views = std::min(o.max_views, trajectory.size());
  out.views = views;
  // The views' poses, evenly spaced over the trajectory; each view's visible samples, in parallel.
  std::vector<std::size_t> pose_of(views);
  for (std::size_t k = 0; k < views; ++k) pose_of[k] = views == 1 ? 0 : k * (trajectory.size() - 1) / (views - 1);
  std::vector<std::vector<std::uint32_t>> seen_by(views);
  parallel_for(0, static_cast<std::ptrdiff_t>(views), [&](std::ptrdiff_t k) {
    seen_by[static_cast<std::size_t>(k)] =
        visible_samples(m, samples, trajectory[pose_of[static_cast<std::size_t>(k)]].world_from_camera, camera, o);
  });
  // Distinct directions per sample, greedily: a view counts if it is far enough from every one counted.
  const auto max_cos = static_cast<float>(std::cos(o.min_separation_deg * kDegree));
  const auto cap = static_cast<std::size_t>(o.min_directions);
  std::vector<std::vector<Eigen::Vector3f>> directions(samples.size());
  for (std::size_t k = 0; k < views; ++k) {
    if (seen_by[k].size() > out.best_view_samples) {
      out.best_view_samples = seen_by[k].size();
      out.best_view = static_cast<std::int64_t>(pose_of[k]);
    }
    const Eigen::Vector3f centre = trajectory[pose_of[k]].world_from_camera.translation().cast<float>();
    for (const std::uint32_t i : seen_by[k]) {
      std::vector<Eigen::Vector3f>& d = directions[i];
      if (d.size() >= cap) continue;
      const Eigen::Vector3f dir = (centre - m.vertices[samples[i]]).normalized();
      if (std::all_of(d.begin(), d.end(), [&](const Eigen::Vector3f& e) { return e.dot(dir) < max_cos; }))
        d.push_back(dir);
    }
  }
  for (const auto& d : directions) {
    out.seen += d.empty() ? 0 : 1;
    out.covered += d.size() >= cap ? 1 : 0;
  }
  return out;
}

}  // namespace objscan::inspect
