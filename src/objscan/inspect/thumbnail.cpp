#include "objscan/inspect/thumbnail.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "objscan/core/error.h"

namespace objscan::inspect {

void ThumbnailOptions::check() const {
  require(size_px >= 16 && size_px <= 4096, "thumbnail size_px must be in [16, 4096], got {}", size_px);
  require(supersample >= 1 && supersample <= 4, "thumbnail supersample must be in [1, 4], got {}", supersample);
  require(fov_deg > 5 && fov_deg < 150, "thumbnail fov_deg must be in (5, 150), got {}", fov_deg);
  require(std::isfinite(margin) && margin >= 1, "thumbnail margin must be >= 1, got {}", margin);
  require(radius_percentile > 0 && radius_percentile <= 100, "thumbnail radius_percentile must be in (0, 100], got {}",
          radius_percentile);
  raster.check();
}

namespace {

PinholeCamera square_camera(int size, double fov_deg) {
  PinholeCamera c;
  c.width = c.height = size;
  c.fx = c.fy = 0.5 * size / std::tan(0.5 * fov_deg * std::numbers::pi / 180.0);
  c.cx = c.cy = 0.5 * size - 0.5;
  return c;
}

// The per-axis median of the points.
Eigen::Vector3f median_point(std::vector<Eigen::Vector3f> p) {
  Eigen::Vector3f m;
  for (int a = 0; a < 3; ++a) {
    const auto mid = p.begin() + static_cast<std::ptrdiff_t>(p.size() / 2);
    std::nth_element(p.begin(), mid, p.end(),
                     [a](const Eigen::Vector3f& x, const Eigen::Vector3f& y) { return x[a] < y[a]; });
    m[a] = (*mid)[a];
  }
  return m;
}

// A camera at `eye` looking at `target`, its image's down direction near `down`.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& down) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = down.cross(z);
  if (x.norm() < 1e-6) x = z.unitOrthogonal();
  x.normalize();
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace

ThumbnailView choose_view(const TriangleMesh& m, std::span<const std::uint32_t> samples, const Trajectory& trajectory,
                          std::int64_t best_pose, const PinholeCamera& scan_camera, const CoverageOptions& visibility,
                          const ThumbnailOptions& o) {
  o.check();
  ThumbnailView view;
  view.camera = square_camera(o.size_px, o.fov_deg);
  // What the chosen pose saw (all samples for the default view, or if it saw nothing).
  std::vector<Eigen::Vector3f> seen;
  Pose from = Pose::Identity();
  if (best_pose >= 0 && static_cast<std::size_t>(best_pose) < trajectory.size()) {
    from = trajectory[static_cast<std::size_t>(best_pose)].world_from_camera;
    for (const std::uint32_t i : visible_samples(m, samples, from, scan_camera, visibility))
      seen.push_back(m.vertices[samples[i]]);
    view.from_pose = best_pose;
  } else if (!trajectory.empty()) {
    from = trajectory.front().world_from_camera;
  }
  if (seen.empty())
    for (const std::uint32_t i : samples) seen.push_back(m.vertices[i]);
  if (seen.empty()) return view;
  view.target = median_point(seen);
  std::vector<float> r(seen.size());
  for (std::size_t i = 0; i < seen.size(); ++i) r[i] = (seen[i] - view.target).norm();
  const auto k =
      static_cast<std::size_t>(std::min<double>(double(r.size() - 1), o.radius_percentile / 100.0 * double(r.size())));
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(k), r.end());
  view.radius_m = std::max(1e-3, double(r[k]));
  const Eigen::Vector3d target = view.target.cast<double>();
  Eigen::Vector3d back = from.translation() - target;
  if (back.norm() < 1e-6) back = -from.linear().col(2);
  const double distance = o.margin * view.radius_m / std::sin(0.5 * o.fov_deg * std::numbers::pi / 180.0);
  view.world_from_camera = look_at(target + distance * back.normalized(), target, from.linear().col(1));
  return view;
}

ImageRgb8 render_thumbnail(const TriangleMesh& m, const ThumbnailView& view, const ThumbnailOptions& o) {
  o.check();
  const int s = o.supersample, size = o.size_px;
  PinholeCamera big = view.camera;
  big.width = big.height = size * s;
  big.fx *= s;
  big.fy *= s;
  big.cx = (view.camera.cx + 0.5) * s - 0.5;
  big.cy = (view.camera.cy + 0.5) * s - 0.5;
  ImageRgb8 fine;
  rasterize(m, big, view.world_from_camera, fine, o.raster);
  if (s == 1) return fine;
  ImageRgb8 out(size, size);
  const int n = s * s;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int r = 0, g = 0, b = 0;
      for (int dy = 0; dy < s; ++dy)
        for (int dx = 0; dx < s; ++dx) {
          const Rgb8& p = fine(x * s + dx, y * s + dy);
          r += p.r, g += p.g, b += p.b;
        }
      out(x, y) = {static_cast<std::uint8_t>((r + n / 2) / n), static_cast<std::uint8_t>((g + n / 2) / n),
                   static_cast<std::uint8_t>((b + n / 2) / n)};
    }
  return out;
}

}  // namespace objscan::inspect
