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

// The frame's back-projected depth (every pixel_step-th pixel) in the world.
std::vector<Eigen::Vector3f> world_points(const RgbdFrame& f, const PinholeCamera& c, const Pose& world_from_camera,
                                          const ConsistencyOptions& o) {
  const Eigen::Isometry3f T = world_from_camera.cast<float>();
  std::vector<Eigen::Vector3f> out;
  for (int y = 0; y < f.depth_m.height(); y += o.pixel_step)
    for (int x = 0; x < f.depth_m.width(); x += o.pixel_step) {
      const float z = f.depth_m(x, y);
      if (!(z >= o.tsdf.depth_min_m && z <= o.tsdf.depth_max_m)) continue;
      out.push_back(T * Eigen::Vector3f(float((x - c.cx) / c.fx) * z, float((y - c.cy) / c.fy) * z, z));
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
}

Consistency measure_consistency(io::FrameSource& source, const Trajectory& trajectory, const ConsistencyOptions& o) {
  o.check();
  const std::map<std::int64_t, Pose> poses = by_index(trajectory);
  tsdf::TsdfVolume volume(o.tsdf);
  Consistency out;
  RgbdFrame f;
  source.reset();
  while (source.next(f) != io::FrameStatus::kEnd) {
    if (auto it = poses.find(f.index); it != poses.end() && !f.depth_m.empty()) {
      volume.integrate(f, source.camera(), it->second);
      ++out.frames_fused;
    }
  }
  require(out.frames_fused > 0, "{}: no frame has a pose in the trajectory", source.path().string());
  std::unique_ptr<PointIndex> vertices;
  if (o.to_mesh_vertices) {
    const TriangleMesh mesh = volume.extract_mesh();
    require(!mesh.vertices.empty(), "{}: the fused frames give no surface", source.path().string());
    vertices = std::make_unique<PointIndex>(mesh.vertices);
  }
  source.reset();
  std::vector<double> all, one;
  std::size_t posed = 0;
  while (source.next(f) != io::FrameStatus::kEnd) {
    const auto it = poses.find(f.index);
    if (it == poses.end() || f.depth_m.empty() || posed++ % static_cast<std::size_t>(o.every) != 0) continue;
    const std::vector<Eigen::Vector3f> points = world_points(f, source.camera(), it->second, o);
    if (points.empty()) continue;
    distances(points, volume, vertices.get(), o, one);
    all.insert(all.end(), one.begin(), one.end());
    out.frames.push_back({f.index, percentile(one, 50.0), one.size()});
  }
  out.frames_measured = out.frames.size();
  out.points = all.size();
  if (!all.empty()) {
    out.median_m = percentile(all, 50.0);
    out.p90_m = percentile(all, 90.0);
    out.within = double(std::count_if(all.begin(), all.end(), [&](double d) { return d <= o.within_m; })) /
                 double(all.size());
  }
  return out;
}

}  // namespace objscan::eval
