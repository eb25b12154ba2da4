// TSDF benchmarks on 640x480 frames: the 7-Scenes redkitchen from
// ../shared/data when present (its own poses), else the synth tabletop orbit
// with Carmine noise. bench/open3d_tsdf.py runs Open3D on the same frames
// and prints both side by side.
//
//   BM_Integrate/<voxel_um>/<1 thread> one frame into a volume that already holds the
//                                scene around it (steady state: frames 0-39 cycled)
//   BM_IntegrateStream/<voxel_um> frames 0, 1, 2, ... in order into a growing volume
//   BM_Raycast/<w>/<h>/<1 thread>/<colour> the model of frames 0-99 from their poses
//                                (colour 0: depth, vertex, normal only, as a tracker asks)
//   BM_RaycastNear/<w>/<h>       the same, each ray searching near the depth of the frame
//                                at that pose (raycast_near, as the tracker asks)
//   BM_MarchingCubes/<voxel_um>  the mesh of all frames (500 for 7-Scenes)
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "objscan/core/parallel.h"
#include "objscan/io/frame_source.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "objscan/tsdf/volume.h"

namespace objscan::tsdf {
namespace {

namespace fs = std::filesystem;

struct Frames {
  std::vector<RgbdFrame> frames;
  PinholeCamera camera;
  std::string origin;
};

std::optional<fs::path> kitchen() {
  fs::path root = std::getenv("OBJSCAN_SHARED_DATA") ? fs::path(std::getenv("OBJSCAN_SHARED_DATA"))
                                                     : fs::path(OBJSCAN_SOURCE_DIR).parent_path() / "shared" / "data";
  if (fs::is_directory(root / "7scenes-redkitchen")) return root / "7scenes-redkitchen";
  return std::nullopt;
}

Frames load_frames() {
  Frames f;
  if (const auto path = kitchen()) {
    io::SourceOptions o;
    o.compute_intensity = false;
    auto src = io::open_frame_source(*path, o);
    f.camera = src->camera();
    f.origin = "7scenes-redkitchen";
    RgbdFrame frame;
    while (src->next(frame) == io::FrameStatus::kOk)
      if (frame.world_from_camera_gt) f.frames.push_back(frame);
    return f;
  }
  synth::PathOptions po;
  po.frames = 300;
  f.camera = PinholeCamera::primesense();
  f.origin = "synth tabletop (Carmine noise)";
  const synth::SequenceRenderer seq(synth::make_scene("tabletop"), synth::make_path("orbit", po), f.camera);
  for (std::size_t i = 0; i < seq.size(); ++i) f.frames.push_back(seq.render(i));
  return f;
}

const Frames& frames() {
  static const Frames f = load_frames();
  return f;
}

TsdfOptions options_for(std::int64_t voxel_um) {
  TsdfOptions o;
  if (voxel_um > 0) o.voxel_size_m = static_cast<double>(voxel_um) * 1e-6;
  return o;
}

// A volume holding frames [0, n), built once per voxel size.
const TsdfVolume& fused(std::size_t n, std::int64_t voxel_um) {
  static std::map<std::pair<std::size_t, std::int64_t>, std::unique_ptr<TsdfVolume>> cache;
  auto& v = cache[{n, voxel_um}];
  if (!v) {
    v = std::make_unique<TsdfVolume>(options_for(voxel_um));
    const Frames& f = frames();
    for (std::size_t i = 0; i < std::min(n, f.frames.size()); ++i)
      v->integrate(f.frames[i], f.camera, *f.frames[i].world_from_camera_gt);
  }
  return *v;
}

void report(benchmark::State& state, const IntegrateStats& sum, std::size_t frames_done, const TsdfVolume& v) {
  const double n = static_cast<double>(std::max<std::size_t>(frames_done, 1));
  state.counters["alloc_ms"] = sum.allocate_ms / n;
  state.counters["prep_ms"] = sum.prepare_ms / n;
  state.counters["fuse_ms"] = sum.integrate_ms / n;
  state.counters["blocks_touched"] = static_cast<double>(sum.blocks_touched) / n;
  state.counters["blocks"] = static_cast<double>(v.num_blocks());
  state.counters["MB"] = static_cast<double>(v.memory_bytes()) / 1e6;
  state.SetLabel(frames().origin);
}

// range(1) = 1: one thread (its CPU time is robust to other load on the machine).
void BM_Integrate(benchmark::State& state) {
  const Frames& f = frames();
  ThreadLimit limit(static_cast<int>(state.range(1)));
  constexpr std::size_t kCycle = 40;
  TsdfVolume v(options_for(state.range(0)));
  for (std::size_t i = 0; i < kCycle; ++i) v.integrate(f.frames[i], f.camera, *f.frames[i].world_from_camera_gt);
  IntegrateStats sum;
  std::size_t k = 0;
  for (auto _ : state) {
    const RgbdFrame& frame = f.frames[k % kCycle];
    const IntegrateStats s = v.integrate(frame, f.camera, *frame.world_from_camera_gt);
    sum.allocate_ms += s.allocate_ms;
    sum.prepare_ms += s.prepare_ms;
    sum.integrate_ms += s.integrate_ms;
    sum.blocks_touched += s.blocks_touched;
    ++k;
  }
  report(state, sum, k, v);
}
BENCHMARK(BM_Integrate)->Args({0, 0})->Args({4000, 0})->Args({0, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_IntegrateStream(benchmark::State& state) {
  const Frames& f = frames();
  auto v = std::make_unique<TsdfVolume>(options_for(state.range(0)));
  IntegrateStats sum;
  std::size_t k = 0, total = 0;
  for (auto _ : state) {
    if (k == f.frames.size()) {
      state.PauseTiming();
      v = std::make_unique<TsdfVolume>(options_for(state.range(0)));
      k = 0;
      state.ResumeTiming();
    }
    const IntegrateStats s = v->integrate(f.frames[k], f.camera, *f.frames[k].world_from_camera_gt);
    sum.allocate_ms += s.allocate_ms;
    sum.prepare_ms += s.prepare_ms;
    sum.integrate_ms += s.integrate_ms;
    sum.blocks_touched += s.blocks_touched;
    ++k;
    ++total;
  }
  report(state, sum, total, *v);
}
BENCHMARK(BM_IntegrateStream)->Arg(0)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Raycast(benchmark::State& state) {
  const Frames& f = frames();
  ThreadLimit limit(static_cast<int>(state.range(2)));
  const TsdfVolume& v = fused(100, 0);
  const PinholeCamera cam = f.camera.scaled(static_cast<double>(state.range(0)) / f.camera.width);
  RaycastMaps maps;
  RaycastOptions options;
  options.compute_colors = state.range(3) != 0;
  std::size_t k = 0;
  double hits = 0;
  for (auto _ : state) {
    const std::size_t i = (k++ * 10) % std::min<std::size_t>(100, f.frames.size());
    v.raycast(cam, *f.frames[i].world_from_camera_gt, maps, options);
    state.PauseTiming();
    hits += hit_fraction(maps);
    state.ResumeTiming();
  }
  state.counters["hit_fraction"] = hits / static_cast<double>(std::max<std::size_t>(k, 1));
  state.SetLabel(f.origin);
}
BENCHMARK(BM_Raycast)
    ->Args({640, 480, 0, 1})
    ->Args({320, 240, 0, 1})
    ->Args({320, 240, 0, 0})
    ->Args({640, 480, 1, 1})
    ->Args({320, 240, 1, 0})
    ->Args({160, 120, 0, 0})
    ->Args({80, 60, 0, 0})
    ->Args({160, 120, 1, 0})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RaycastNear(benchmark::State& state) {
  const Frames& f = frames();
  const TsdfVolume& v = fused(100, 0);
  const PinholeCamera cam = f.camera.scaled(static_cast<double>(state.range(0)) / f.camera.width);
  RaycastMaps maps;
  RaycastOptions options;
  options.compute_colors = false;
  std::size_t k = 0;
  double hits = 0;
  for (auto _ : state) {
    const RgbdFrame& frame = f.frames[(k++ * 10) % std::min<std::size_t>(100, f.frames.size())];
    v.raycast_near(cam, *frame.world_from_camera_gt, frame.depth_m, f.camera, maps, options);
    state.PauseTiming();
    hits += hit_fraction(maps);
    state.ResumeTiming();
  }
  state.counters["hit_fraction"] = hits / static_cast<double>(std::max<std::size_t>(k, 1));
  state.SetLabel(f.origin);
}
BENCHMARK(BM_RaycastNear)->Args({80, 60})->Args({160, 120})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MarchingCubes(benchmark::State& state) {
  const TsdfVolume& v = fused(frames().frames.size(), state.range(0));
  std::size_t triangles = 0, vertices = 0;
  for (auto _ : state) {
    const TriangleMesh m = v.extract_mesh();
    triangles = m.triangles.size();
    vertices = m.vertices.size();
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["blocks"] = static_cast<double>(v.num_blocks());
  state.SetLabel(frames().origin);
}
BENCHMARK(BM_MarchingCubes)->Arg(0)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace objscan::tsdf
