// Scene registration (stages 2-4 of the high-fidelity pipeline):
// register_fragments (pairs + line-process optimisation) and
// refine_registration (multi-scale coloured ICP per kept edge, optimised
// again), one run each (they take seconds):
//   Synth:   six synthetic tabletop fragments around a closed orbit, with
//            drift (tests/scene/scene_fixtures.h, voxel 2 cm); counters give
//            the pose error against ground truth after each stage.
//   Open3d:  Open3D's own fragments of ICL-NUIM livingroom1 (211 frames, 3
//            fragments) as bench/open3d_reconstruction.py leaves them:
//            OBJSCAN_SCENE_BENCH_DIR=/tmp/o3d_recon/dataset (fragments/*.ply,
//            fragments/fragment_optimized_*.json for the odometry start,
//            scene/refined_registration_optimized.json to compare with);
//            voxel 5 cm, Open3D's defaults. Skipped without the folder.
// Run: OBJSCAN_SCENE_BENCH_DIR=/tmp/o3d_recon/dataset build/bench/bench_scene
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "../tests/scene/scene_fixtures.h"  // the synthetic fragments of the tests
#include "objscan/io/ply.h"
#include "objscan/posegraph/pose_graph_io.h"
#include "objscan/scene/scene_registration.h"

namespace fs = std::filesystem;
using namespace objscan;
using namespace objscan::scene;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Largest rotation (deg) and translation (cm) difference of the poses relative to node 0.
std::pair<double, double> max_difference(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  double r = 0, t = 0;
  for (std::size_t f = 0; f < std::min(a.size(), b.size()); ++f) {
    const Pose x = a[0].inverse() * a[f], y = b[0].inverse() * b[f];
    r = std::max(r, rotation_distance(x, y) / kDeg);
    t = std::max(t, 100.0 * translation_distance(x, y));
  }
  return {r, t};
}

void report(benchmark::State& state, const SceneRegistrationResult& reg, const SceneRegistrationResult& ref,
            const std::vector<Pose>& compare_to, const std::string& prefix) {
  const nlohmann::json j = reg.to_json();
  state.counters["pairs"] = j["pairs_tried"].get<double>();
  state.counters["loops_kept"] = j["loop_closures_kept"].get<double>();
  state.counters["pruned"] = j["pruned"].get<double>();
  state.counters["reg_prep_s"] = reg.preprocess_seconds;
  state.counters["reg_pairs_s"] = reg.pairs_seconds;
  state.counters["reg_opt_s"] = reg.optimise_seconds;
  state.counters["ref_prep_s"] = ref.preprocess_seconds;
  state.counters["ref_pairs_s"] = ref.pairs_seconds;
  state.counters["ref_opt_s"] = ref.optimise_seconds;
  const auto [r3, t3] = max_difference(reg.graph.nodes, compare_to);
  const auto [r4, t4] = max_difference(ref.graph.nodes, compare_to);
  state.counters[prefix + "3_deg"] = r3;
  state.counters[prefix + "3_cm"] = t3;
  state.counters[prefix + "4_deg"] = r4;
  state.counters[prefix + "4_cm"] = t4;
}

void BM_Synth(benchmark::State& state) {
  const testing::FragmentSet set = testing::make_fragment_set();
  SceneRegistrationOptions o;
  o.voxel_size = 0.02;
  SceneRegistrationResult reg, ref;
  for (auto _ : state) {
    reg = register_fragments(set.fragments, o);
    ref = refine_registration(set.fragments, reg, o);
  }
  report(state, reg, ref, set.world_from_fragment_gt, "err");
}

// Open3D's fragments with the start Open3D's register_fragments uses for an
// adjacent pair: t_from_s = (last node of fragment s)^-1.
std::vector<FragmentInput> read_open3d_fragments(const fs::path& dir) {
  std::vector<FragmentInput> out;
  for (int k = 0;; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "fragments/fragment_%03d.ply", k);
    if (!fs::exists(dir / name)) break;
    FragmentInput f;
    f.cloud = io::read_ply_point_cloud(dir / name);
    if (k > 0) {
      std::snprintf(name, sizeof name, "fragments/fragment_optimized_%03d.json", k - 1);
      const posegraph::PoseGraph g = posegraph::read_pose_graph(dir / name);
      f.world_from_fragment = out.back().world_from_fragment * g.nodes.back();
    }
    out.push_back(std::move(f));
  }
  return out;
}

void BM_Open3d(benchmark::State& state) {
  const char* env = std::getenv("OBJSCAN_SCENE_BENCH_DIR");
  if (!env || !fs::exists(fs::path(env) / "fragments")) {
    state.SkipWithError("set OBJSCAN_SCENE_BENCH_DIR to the dataset folder of bench/open3d_reconstruction.py");
    return;
  }
  const std::vector<FragmentInput> fragments = read_open3d_fragments(env);
  std::vector<Pose> open3d;
  const fs::path refined = fs::path(env) / "scene" / "refined_registration_optimized.json";
  if (fs::exists(refined)) open3d = posegraph::read_pose_graph(refined).nodes;
  SceneRegistrationOptions o;  // Open3D's defaults: voxel 5 cm, coloured ICP, RANSAC
  SceneRegistrationResult reg, ref;
  for (auto _ : state) {
    reg = register_fragments(fragments, o);
    ref = refine_registration(fragments, reg, o);
  }
  std::size_t points = 0;
  for (const auto& f : fragments) points += f.cloud.points.size();
  state.counters["fragments"] = static_cast<double>(fragments.size());
  state.counters["points"] = static_cast<double>(points);
  report(state, reg, ref, open3d.empty() ? ref.graph.nodes : open3d, "vs_o3d");
}

}  // namespace

BENCHMARK(BM_Synth)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Open3d)->Unit(benchmark::kSecond)->Iterations(1);
