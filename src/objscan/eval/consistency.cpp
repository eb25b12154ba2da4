#include "objscan/eval/consistency.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "objscan/core/error.h"
#include "objscan/eval/nearest_distance.h"
#include "objscan/tsdf/volume.h"

namespace objscan::eval {

namespace {

std::map<std::int64_t, Pose> by_index(const Trajectory& t) {
  std::map<std::int64_t, Pose> m;
  for (const StampedPose& p : t) m[p.index] = p.world_from_camera;
  return m;
}

// The p-th percentile (nearest rank) of v; v is reordered.
double percentile(std::vector<double>& v, double p) {
  const auto k = static_cast<std::ptrdiff_t>(std::min<double>(double(v.size()) - 1.0, std::floor(p / 100.0 * double(v.size()))));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

// A frame's back-projected depth (every pixel_step-th pixel) in the world, and
// how near the surface each point must be to count as within.
struct FramePoints {
  std::vector<Eigen::Vector3f> world;
  std::vector<float> tolerance_m;  // max(within_m, noise_k * sigma(z))
};

FramePoints world_points(const RgbdFrame& f, const PinholeCamera& c, const Pose& world_from_camera,
                         const ConsistencyOptions& o) {
  const Eigen::Isometry3f T = world_from_camera.cast<float>();
  const auto within = static_cast<float>(o.within_m), noise = static_cast<float>(o.noise_k * o.noise_sigma_per_m);
  FramePoints out;
  for (int y = 0; y < f.depth_m.height(); y += o.pixel_step)
    for (int x = 0; x < f.depth_m.width(); x += o.pixel_step) {
      const float z = f.depth_m(x, y);
      if (!(z >= o.tsdf.depth_min_m && z <= o.tsdf.depth_max_m)) continue;
      out.world.push_back(T * Eigen::Vector3f(float((x - c.cx) / c.fx) * z, float((y - c.cy) / c.fy) * z, z));
      out.tolerance_m.push_back(std::max(within, noise * z * z));
    }
  return out;
}

// Their distances to the fused surface (ConsistencyOptions::to_mesh_vertices).
void distances(const std::vector<Eigen::Vector3f>& points, const tsdf::TsdfVolume& volume, const PointIndex* vertices,
               const ConsistencyOptions& o, std::vector<double>& out) {
  if (vertices) {
    out = vertices->nearest_distances(points);
    return;
  }
  const float trunc = static_cast<float>(o.tsdf.sdf_trunc_m);
  out.clear();
  for (const Eigen::Vector3f& p : points) {
    const std::optional<float> sdf = volume.sdf_at(p);
    out.push_back(sdf ? std::min(std::abs(*sdf), trunc) : trunc);
  }
}

}  // namespace

void ConsistencyOptions::check() const {
  tsdf.check();
  require(every >= 1, "consistency every must be >= 1, got {}", every);
  require(pixel_step >= 1, "consistency pixel_step must be >= 1, got {}", pixel_step);
  require(std::isfinite(within_m) && within_m > 0.0, "consistency within_m must be > 0, got {}", within_m);
  require(std::isfinite(noise_sigma_per_m) && noise_sigma_per_m >= 0.0,
          "consistency noise_sigma_per_m must be >= 0, got {}", noise_sigma_per_m);
  require(std::isfinite(noise_k) && noise_k > 0.0, "consistency noise_k must be > 0, got {}", noise_k);
}

namespace {

// How many of the distances d are within their tolerance.
std::size_t count_within(const std::vector<double>& d, const std::vector<float>& tolerance_m) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < d.size(); ++i) n += d[i] <= tolerance_m[i] ? 1 : 0;
  return n;
}

// A frame to measure: its index and back-projected points.
struct MeasuredFrame {
  std::int64_t index = 0;
  FramePoints points;
};

}  // namespace

Consistency measure_consistency(io::FrameSource& source, const Trajectory& trajectory, const ConsistencyOptions& o) {
  o.check();
  const std::map<std::int64_t, Pose> poses = by_index(trajectory);
  tsdf::TsdfVolume volume(o.tsdf);
  Consistency out;
  RgbdFrame f;
  std::vector<MeasuredFrame> kept;  // decode_once: the frames to measure, from the fusion pass
  std::size_t posed = 0;
  const auto measured_now = [&] { return posed++ % static_cast<std::size_t>(o.every) == 0; };
  source.reset();
  while (source.next(f) != io::FrameStatus::kEnd) {
    if (auto it = poses.find(f.index); it != poses.end() && !f.depth_m.empty()) {
      volume.integrate(f, source.camera(), it->second);
      ++out.frames_fused;
      if (o.decode_once && measured_now()) kept.push_back({f.index, world_points(f, source.camera(), it->second, o)});
    }
  }
  require(out.frames_fused > 0, "{}: no frame has a pose in the trajectory", source.path().string());
  std::unique_ptr<PointIndex> vertices;
  if (o.to_mesh_vertices) {
    const TriangleMesh mesh = volume.extract_mesh();
    require(!mesh.vertices.empty(), "{}: the fused frames give no surface", source.path().string());
    vertices = std::make_unique<PointIndex>(mesh.vertices);
  }
  std::vector<double> all, one;
  std::size_t all_within = 0;
  const auto measure = [&](std::int64_t index, const FramePoints& points) {
    if (points.world.empty()) return;
    distances(points.world, volume, vertices.get(), o, one);
    all.insert(all.end(), one.begin(), one.end());
    const std::size_t within = count_within(one, points.tolerance_m);
    all_within += within;
    out.frames.push_back({index, percentile(one, 50.0), double(within) / double(one.size()), one.size()});
  };
  if (o.decode_once) {
    for (const MeasuredFrame& m : kept) measure(m.index, m.points);
  } else {
    source.reset();
    posed = 0;
    while (source.next(f) != io::FrameStatus::kEnd) {
      const auto it = poses.find(f.index);
      if (it == poses.end() || f.depth_m.empty() || !measured_now()) continue;
      measure(f.index, world_points(f, source.camera(), it->second, o));
    }
  }
  out.frames_measured = out.frames.size();
  out.points = all.size();
  if (!all.empty()) {
    out.within = double(all_within) / double(all.size());
    out.median_m = percentile(all, 50.0);
    out.p90_m = percentile(all, 90.0);
  }
  return out;
}

}  // namespace objscan::eval
