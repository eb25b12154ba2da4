// The mesh stages of objscan inspect on a reconstruction-sized mesh (a
// 600 x 600 grid of 5 mm cells with a bump: 720,000 triangles, about a 3 m^2
// object region at the reconstruction's 5.86 mm voxels): topology (pieces,
// boundary loops), ghosting, coverage from 60 views, the 256 x 256 thumbnail.
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "objscan/inspect/coverage.h"
#include "objscan/inspect/ghosting.h"
#include "objscan/inspect/mesh_topology.h"
#include "objscan/inspect/surface_samples.h"
#include "objscan/inspect/thumbnail.h"

namespace {

using namespace objscan;

const TriangleMesh& mesh() {
  static const TriangleMesh m = [] {
    TriangleMesh out;
    const int n = 600;
    const float cell = 0.005f;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float x = (float(i) - n / 2.0f) * cell, y = (float(j) - n / 2.0f) * cell;
        const float z = 0.3f * std::exp(-(x * x + y * y) / 0.08f);
        out.vertices.emplace_back(x, y, z);
        out.normals.push_back(Eigen::Vector3f(0.3f * x / 0.04f * z, 0.3f * y / 0.04f * z, 0.3f).normalized());
        out.colors.push_back({static_cast<std::uint8_t>(i % 256), static_cast<std::uint8_t>(j % 256), 128});
      }
    const auto v = [n](int i, int j) { return j * (n + 1) + i; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        out.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
        out.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
      }
    return out;
  }();
  return m;
}

Trajectory orbit() {
  Trajectory t;
  for (int k = 0; k < 300; ++k) {
    const double a = 2 * std::numbers::pi * k / 300;
    const Eigen::Vector3d eye(1.2 * std::cos(a), 1.2 * std::sin(a), 0.9);
    const Eigen::Vector3d z = (Eigen::Vector3d(0, 0, 0.1) - eye).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(0, 0, -1).cross(z).normalized();
    Pose p = Pose::Identity();
    p.linear().col(0) = x;
    p.linear().col(1) = z.cross(x);
    p.linear().col(2) = z;
    p.translation() = eye;
    t.push_back({double(k), k, p});
  }
  return t;
}

void BM_Topology(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(inspect::measure_topology(mesh()));
}
BENCHMARK(BM_Topology)->Unit(benchmark::kMillisecond);

void BM_Ghosting(benchmark::State& state) {
  const auto samples = inspect::sample_vertices(mesh(), 20000);
  for (auto _ : state) benchmark::DoNotOptimize(inspect::measure_ghosting(mesh(), samples));
}
BENCHMARK(BM_Ghosting)->Unit(benchmark::kMillisecond);

void BM_Coverage(benchmark::State& state) {
  const auto samples = inspect::sample_vertices(mesh(), 20000);
  const Trajectory t = orbit();
  for (auto _ : state)
    benchmark::DoNotOptimize(inspect::measure_coverage(mesh(), samples, t, PinholeCamera::primesense()));
}
BENCHMARK(BM_Coverage)->Unit(benchmark::kMillisecond);

void BM_Thumbnail(benchmark::State& state) {
  const auto samples = inspect::sample_vertices(mesh(), 20000);
  const Trajectory t = orbit();
  const inspect::Coverage c = inspect::measure_coverage(mesh(), samples, t, PinholeCamera::primesense());
  const inspect::ThumbnailOptions o;
  for (auto _ : state) {
    const inspect::ThumbnailView view =
        inspect::choose_view(mesh(), samples, t, c.best_view, PinholeCamera::primesense(), {}, o);
    benchmark::DoNotOptimize(inspect::render_thumbnail(mesh(), view, o));
  }
}
BENCHMARK(BM_Thumbnail)->Unit(benchmark::kMillisecond);

}  // namespace
