// Stages 2-4 driver: scene::register_fragments and scene::refine_registration
// (layer scene), their pose graphs written to outdir/scene, reused on resume.
#include <chrono>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/hifi/digest.h"
#include "objscan/hifi/fragment_io.h"
#include "objscan/hifi/stages.h"
#include "objscan/io/ply.h"
#include "objscan/posegraph/pose_graph_io.h"

namespace objscan::hifi::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

// Version of the scene rules that are not options (see run_scene).
constexpr const char* kSceneRules = "scene-rules-2: unchained borders global, unplaced fragments out";

double s_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A stage's manifest: its digest and report.
struct Manifest {
  std::string digest;
  json report;
};

std::optional<Manifest> read_manifest(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  try {
    const json j = json::parse(read_file(path));
    return Manifest{j.at("digest").get<std::string>(), j.at("report")};
  } catch (const Error&) {
    return std::nullopt;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

void write_manifest(const fs::path& path, const std::string& d, const json& report, double seconds) {
  write_file_atomic(path, json{{"digest", d}, {"seconds", seconds}, {"report", report}}.dump(1) + "\n");
}

// The stage's graph if its manifest matches `d` and the graph reads.
std::optional<std::pair<posegraph::PoseGraph, json>> reuse(const fs::path& manifest, const fs::path& graph,
                                                           const std::string& d, std::size_t nodes) {
  const std::optional<Manifest> m = read_manifest(manifest);
  if (!m || m->digest != d) return std::nullopt;
  try {
    posegraph::PoseGraph g = posegraph::read_pose_graph(graph);
    if (g.nodes.size() != nodes) return std::nullopt;
    return std::make_pair(std::move(g), m->report);
  } catch (const Error&) {
    return std::nullopt;
  }
}

// Open3D's global_registration.json: the accepted pairs as edges, the chained
// poses as nodes, before optimisation.
posegraph::PoseGraph unoptimised_graph(const scene::SceneRegistrationResult& res, const std::vector<Pose>& initial) {
  posegraph::PoseGraph g;
  g.nodes = initial;
  for (const scene::PairRegistration& p : res.pairs) {
    if (!p.accepted) continue;
    posegraph::PoseGraphEdge e;
    e.i = p.target;
    e.j = p.source;
    e.i_from_j = p.result.target_from_source;
    e.information = p.information;
    e.uncertain = !p.adjacent;
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace

std::string run_scene(const HifiOptions& o, const fs::path& outdir, const std::string& fragments_digest,
                      const StageCallback& cb, HifiResult& r) {
  const std::vector<Pose> initial = chained_poses(r.fragments);
  r.world_from_fragment = initial;
  // Stage 2-3's digest leaves out the options only stage 4 reads.
  json reg_options = scene::to_json(o.scene);
  const json ref_options = {{"refine_voxel_factors", reg_options["refine_voxel_factors"]},
                            {"refine_iterations", reg_options["refine_iterations"]}};
  reg_options.erase("refine_voxel_factors");
  reg_options.erase("refine_iterations");
  // kSceneRules names the rules that are no option (a lost border registered
  // globally, unplaced fragments left out): outputs of other rules are stale.
  const std::string d_reg = digest(fragments_digest + reg_options.dump() + kSceneRules);
  const std::string d_ref = digest(d_reg + ref_options.dump());
  r.placed.assign(r.fragments.size(), true);
  if (r.fragments.size() < 2) {
    r.registration = r.refinement = {{"skipped", "one fragment"}};
    return d_ref;
  }
  fs::create_directories(outdir / "scene");
  const fs::path reg_manifest = outdir / "scene" / "registration.manifest.json";
  const fs::path reg_graph = outdir / "scene" / "global_registration_optimized.json";
  const fs::path ref_manifest = outdir / "scene" / "refinement.manifest.json";
  const fs::path ref_graph = outdir / "scene" / "refined_registration_optimized.json";
  const std::size_t n = r.fragments.size();
  std::vector<scene::FragmentInput> inputs;
  inputs.reserve(n);
  for (std::size_t s = 0; s < n; ++s) {
    const fs::path ply = fragment_file(outdir, r.fragments[s].id, ".ply");
    inputs.push_back({PointCloud{}, initial[s], s == 0 || !r.fragments[s - 1].lost,
                      [ply] { return io::read_ply_point_cloud(ply); }});
  }

  if (o.resume) {
    if (auto done = reuse(ref_manifest, ref_graph, d_ref, n)) {
      // Stage 4's outputs stand for both stages (its digest covers stage 2-3's).
      r.reused.registration = r.reused.refinement = true;
      const std::optional<Manifest> m = read_manifest(reg_manifest);
      r.registration = m ? m->report : json(nullptr);
      r.refinement = done->second;
      r.world_from_fragment = done->first.nodes;
      r.placed = scene::placed_fragments(done->first);
      return d_ref;
    }
  }
  scene::SceneRegistrationResult registered;
  std::optional<std::pair<posegraph::PoseGraph, json>> reg_done;
  if (o.resume) reg_done = reuse(reg_manifest, reg_graph, d_reg, n);
  if (reg_done) {
    r.reused.registration = true;
    registered.graph = reg_done->first;
    r.registration = reg_done->second;
  } else {
    if (cb) cb("registration", 0, n);
    const auto t0 = Clock::now();
    registered = scene::register_fragments(inputs, o.scene);
    r.seconds.registration = s_since(t0);
    r.registration = registered.to_json();
    posegraph::write_pose_graph(outdir / "scene" / "global_registration.json", unoptimised_graph(registered, initial));
    posegraph::write_pose_graph(reg_graph, registered.graph);
    write_manifest(reg_manifest, d_reg, r.registration, r.seconds.registration);
  }
  if (cb) cb("refinement", 0, n);
  const auto t0 = Clock::now();
  const scene::SceneRegistrationResult refined = scene::refine_registration(inputs, registered, o.scene);
  r.seconds.refinement = s_since(t0);
  r.refinement = refined.to_json();
  posegraph::write_pose_graph(ref_graph, refined.graph);
  write_manifest(ref_manifest, d_ref, r.refinement, r.seconds.refinement);
  r.world_from_fragment = refined.graph.nodes;
  r.placed = refined.placed;
  return d_ref;
}

}  // namespace objscan::hifi::detail
