// End-to-end throughput of `objscan reconstruct` (pipeline::reconstruct, no
// mesh extraction): decoding (pipelined on its own thread), preprocessing,
// odometry, integration and raycast, on 640x480 frames:
//
//   BM_Reconstruct/synth/<threads>     the synth tabletop orbit (Carmine
//                                      noise, 300 frames) as a Redwood zip
//   BM_Reconstruct/7scenes/<threads>/<r> ../shared/data/7scenes-redkitchen
//                                      (500 frames), when present; r = 1:
//                                      colour registered to depth (kinect1,
//                                      tracking/color_registration.h)
//   BM_Preprocess/<threads>            tracking::preprocess (gating, bilateral
//                                      filter, intensity) of one 640x480 frame:
//                                      7-Scenes frame 0 if present, else synth
//   BM_Preprocess/<threads>/1          the bilateral filter alone, same frame
//   BM_Preprocess/<threads>/2          preprocess with kinect1 colour registration
//
// Counters: frames/s of the whole loop, the median ms of each stage, frames
// tracked, and the ATE against the ground truth (mm).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/redwood_writer.h"
#include "objscan/core/parallel.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"
#include "objscan/tracking/preprocess.h"

namespace objscan::pipeline {
namespace {

namespace fs = std::filesystem;

std::optional<fs::path> kitchen() {
  const char* env = std::getenv("OBJSCAN_SHARED_DATA");
  const fs::path root = env ? fs::path(env) : fs::path(OBJSCAN_SOURCE_DIR).parent_path() / "shared" / "data";
  if (fs::is_directory(root / "7scenes-redkitchen")) return root / "7scenes-redkitchen";
  return std::nullopt;
}

// The synth scan, rendered once into a Redwood zip (so decoding is measured too).
const fs::path& synth_scan() {
  static const fs::path zip = [] {
    const fs::path dir = fs::temp_directory_path() / "objscan-bench-pipeline";
    fs::create_directories(dir);
    const fs::path z = dir / "tabletop-orbit-300.zip";
    if (fs::exists(z)) return z;
    synth::PathOptions po;
    po.frames = 300;
    const synth::SequenceRenderer seq(synth::make_scene("tabletop"), synth::make_path("orbit", po),
                                      PinholeCamera::primesense());
    io::RedwoodWriter writer(z, seq.camera());
    for (std::size_t i = 0; i < seq.size(); ++i) writer.add(seq.render(i));
    writer.close();
    return z;
  }();
  return zip;
}

double ate_mm(const Trajectory& gt, const Trajectory& est) {
  if (gt.empty() || est.size() < 3) return -1.0;
  eval::TrajectoryEvalOptions o;
  o.association.method = eval::Association::kIndex;
  return 1e3 * eval::evaluate_trajectory(gt, est, o).ate_m.rmse;
}

void run(benchmark::State& state, const fs::path& scan, bool register_color = false) {
  ReconstructOptions o;
  o.threads = static_cast<int>(state.range(0));
  if (register_color) o.tracker.preprocess.color_registration = tracking::ColorRegistration::kinect_v1();
  o.write_mesh = false;
  const fs::path out = fs::temp_directory_path() / "objscan-bench-pipeline" / "out";
  ReconstructResult r;
  Trajectory gt;
  for (auto _ : state) {
    io::SourceOptions so;
    so.compute_intensity = false;  // as objscan reconstruct: preprocessing makes it
    auto src = io::open_frame_source(scan, so);
    r = reconstruct(*src, o, out);
    state.SetIterationTime(r.loop_s);
    state.PauseTiming();
    gt.clear();
    src->reset();
    RgbdFrame f;
    while (src->next(f) == io::FrameStatus::kOk)
      if (f.world_from_camera_gt) gt.push_back({f.timestamp_s, f.index, *f.world_from_camera_gt});
    state.ResumeTiming();
  }
  const StageMedians& m = r.medians;
  state.counters["fps"] = r.frames_per_second;
  state.counters["tracked"] = static_cast<double>(r.frames_tracked);
  state.counters["frames"] = static_cast<double>(r.frames_read);
  state.counters["read_ms"] = m.read_ms;
  state.counters["decode_ms"] = m.decode_ms;
  state.counters["preproc_ms"] = m.preprocess_ms;
  state.counters["prepare_ms"] = m.prepare_ms;
  state.counters["odom_ms"] = m.odometry_ms;
  state.counters["integ_ms"] = m.integrate_ms;
  state.counters["rayc_ms"] = m.raycast_ms;
  state.counters["frame_ms"] = m.frame_ms;
  state.counters["ate_mm"] = ate_mm(gt, r.trajectory);
  state.SetLabel(r.success ? "success" : "lost at " + std::to_string(r.loss->frame_index));
}

void BM_ReconstructSynth(benchmark::State& state) { run(state, synth_scan()); }

void BM_Reconstruct7Scenes(benchmark::State& state) {
  const auto k = kitchen();
  if (!k) {
    state.SkipWithError("../shared/data/7scenes-redkitchen is absent");
    return;
  }
  run(state, *k, state.range(1) != 0);
}

// One 640x480 frame: 7-Scenes frame 0 when present, else the synth scan's frame 0.
void BM_Preprocess(benchmark::State& state) {
  const auto k = kitchen();
  auto src = io::open_frame_source(k ? *k : synth_scan());
  RgbdFrame f;
  if (src->next(f) != io::FrameStatus::kOk) {
    state.SkipWithError("no frame");
    return;
  }
  const ThreadLimit limit(static_cast<int>(state.range(0)));
  tracking::PreprocessOptions o;
  if (state.range(1) == 2) o.color_registration = tracking::ColorRegistration::kinect_v1();
  tracking::PreprocessedFrame out;
  const PinholeCamera& camera = src->camera();
  tracking::preprocess(f, camera, o, out);
  const bool filter_only = state.range(1) == 1;
  for (auto _ : state) {
    if (filter_only)
      tracking::bilateral_filter(out.depth_m, o, out.depth_filtered_m);
    else
      tracking::preprocess(f, camera, o, out);
    benchmark::DoNotOptimize(out.depth_filtered_m.row(0));
  }
  state.SetLabel(k ? "7scenes" : "synth");
}

BENCHMARK(BM_Preprocess)->Args({2, 0})->Args({2, 1})->Args({2, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructSynth)->Name("BM_Reconstruct/synth")->Arg(2)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_Reconstruct7Scenes)->Name("BM_Reconstruct/7scenes")->Args({2, 0})->Args({2, 1})->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace objscan::pipeline
