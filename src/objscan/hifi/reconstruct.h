// The high-fidelity reconstruction pipeline (Choi, Zhou, Koltun, "Robust
// Reconstruction of Indoor Scenes", CVPR 2015; Open3D's reconstruction
// system, run_system.py), used by Choi et al. 2016 for large objects:
//   1. fragments (fragment.h): tracking, keyframe loop closures, fragment
//      pose graph, fragment cloud;
//   2-3. fragment registration and the scene pose graph with line processes
//      (scene::register_fragments);
//   4. refinement by coloured ICP (scene::refine_registration);
//   5. every frame fused at world_from_fragment * fragment_from_frame into
//      one TSDF, its mesh extracted.
// Fragments are chained by sharing a frame: fragment s+1 starts at fragment
// s's last tracked frame, so world_from_fragment(s+1) = world_from_fragment(s)
// * fragment_from_frame(s, last) exactly (Open3D instead starts s+1 one frame
// later and uses s's last pose as the estimate). After a tracking loss the
// next fragment starts at the first frame that failed; that border has no
// odometry (Fragment::lost): stage 2 registers that pair globally (an
// uncertain edge, never a trusted one) and places the fragment by its best
// accepted loop closure. After stage 3 (and again after stage 4) the
// fragments not connected to fragment 0 by kept edges are unplaced: left out
// of refinement, integration and the trajectory, and listed in the report.
// Status: "success" (no tracking loss), "partial" (a loss, but every
// fragment placed: the mesh is whole), "lost" (some fragment unplaced: the
// placed part's mesh is written as mesh.partial.ply, no mesh.ply).
//
// Outputs in outdir (each written atomically):
//   fragments/fragment_%03d.{ply,json,meta.json}  (fragment_io.h)
//   scene/global_registration.json                 the registered pairs, unoptimised
//   scene/global_registration_optimized.json       after stage 3
//   scene/refined_registration_optimized.json      after stage 4
//   scene/*.manifest.json                          digests and stage reports (resume)
//   mesh.ply (or mesh.partial.ply), trajectory.txt (TUM), trajectory.log
//                 (placed frames only), integration.manifest.json
//   report.json   status, per-stage seconds, fragments (tracked frames, lost
//                 and why, placed), tracking losses, unplaced fragments with
//                 their frame ranges, loop closures found
//                 and pruned (in fragments and between them), what was reused,
//                 options, version, input; written last.
// Resume (options.resume): a stage whose manifest digest (input, options and
// the digests of the stages it reads) matches is skipped and its outputs
// read back; fragments one by one.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/core/trajectory.h"
#include "objscan/hifi/fragment.h"
#include "objscan/hifi/options.h"
#include "objscan/io/frame_source.h"
#include "objscan/scene/scene_registration.h"

namespace objscan::hifi {

// Wall time of each stage in this run (0 for a stage reused from an earlier run).
struct StageSeconds {
  double fragments = 0.0, registration = 0.0, refinement = 0.0, integration = 0.0, total = 0.0;
};

// What was taken from an earlier run's outputs.
struct Reused {
  std::vector<int> fragments;
  bool registration = false;
  bool refinement = false;
  bool integration = false;
};

enum class HifiStatus {
  kSuccess,  // no tracking loss, every fragment placed
  kPartial,  // a tracking loss, but every fragment placed: the mesh is whole
  kLost,     // some fragment unplaced: mesh.partial.ply holds the placed part
};
const char* to_string(HifiStatus status);  // "success", "partial", "lost" (report.json)
// The mesh's file name in outdir for a run of that status:
// pipeline::mesh_file_name, whole unless lost (a partial run's mesh is whole).
const char* mesh_file_name(HifiStatus status);

struct HifiResult {
  std::vector<Fragment> fragments;
  std::vector<Pose> world_from_fragment;   // final (refined); meaningless where !placed
  std::vector<bool> placed;                // per fragment: connected to fragment 0 by kept edges (pose known)
  HifiStatus status = HifiStatus::kSuccess;  // see the top of this file
  nlohmann::json registration, refinement; // the scene stages' reports (SceneRegistrationResult::to_json)
  std::size_t loop_closures_found = 0, loop_closures_pruned = 0;  // inside fragments, all together
  std::size_t lost_borders = 0;            // fragment borders without odometry
  Trajectory trajectory;                   // the tracked frames of placed fragments; world = fragment 0's first camera
  std::size_t frames_tracked = 0;          // tracked frames of all fragments, placed or not
  std::size_t frames_read = 0, frames_unreadable = 0;
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  StageSeconds seconds;
  Reused reused;
  nlohmann::json report;                   // what report.json holds
};

// Progress: the stage ("fragments", "registration", "refinement",
// "integration"), items done and the total if known.
using StageCallback = std::function<void(std::string_view stage, std::size_t done, std::optional<std::size_t> total)>;

// Runs (or resumes) the pipeline on `source` into outdir (created if missing).
// A tracking loss is no error: see status. Throws InvalidArgument for bad options or a scan with no trackable frame,
// IoError / FormatError for unreadable input; mesh.ply is then not written.
HifiResult reconstruct(io::FrameSource& source, const HifiOptions& options, const std::filesystem::path& outdir,
                       const StageCallback& on_progress = {});

}  // namespace objscan::hifi
