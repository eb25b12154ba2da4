// The stages of reconstruct.h, one function each (internal to the layer).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/hifi/reconstruct.h"

namespace objscan::hifi::detail {

// What identifies the input (path, format, camera, frames) for the digests.
nlohmann::json input_json(const io::FrameSource& source);

// Stage 1: fills r.fragments, r.reused.fragments, frames read; returns each
// fragment's digest.
std::vector<std::string> run_fragments(io::FrameSource& source, const HifiOptions& o, const std::filesystem::path& outdir,
                                       const std::string& input_digest, const StageCallback& cb, HifiResult& r);

// world_from_fragment from chaining the fragments (stage 2's initial estimate).
std::vector<Pose> chained_poses(const std::vector<Fragment>& fragments);

// Stages 2-4: fills r.registration, r.refinement, r.world_from_fragment,
// r.placed, r.reused; returns the digest of stage 4's outputs.
std::string run_scene(const HifiOptions& o, const std::filesystem::path& outdir, const std::string& fragments_digest,
                      const StageCallback& cb, HifiResult& r);

// The trajectory: every tracked frame of a placed fragment once (a shared
// border frame from the earlier fragment), world_from_fragment *
// fragment_from_frame, by ordinal; the frames of unplaced fragments are left
// out (their pose is unknown).
struct PosedFrame {
  std::size_t ordinal = 0;
  StampedPose pose;
};
std::vector<PosedFrame> posed_frames(const std::vector<Fragment>& fragments,
                                     const std::vector<Pose>& world_from_fragment, const std::vector<bool>& placed);

// Frames tracked in all fragments, each once (placed or not).
std::size_t tracked_frames(const std::vector<Fragment>& fragments);

// The status from r.fragments (losses) and r.placed.
HifiStatus hifi_status(const HifiResult& r);

// Stage 5: integrates the placed fragments' frames, writes mesh.ply (status
// "lost": mesh.partial.ply, and a stale mesh.ply is removed) and the
// trajectories; fills r.trajectory, mesh counts. Needs r.status.
// mesh_file_name(r.status), or nullptr without write_mesh.
const char* mesh_file_name(const HifiOptions& o, const HifiResult& r);
void run_integration(io::FrameSource& source, const HifiOptions& o, const std::filesystem::path& outdir,
                     const std::string& scene_digest, const StageCallback& cb, HifiResult& r);

// report.json's content.
nlohmann::json make_report(const io::FrameSource& source, const HifiOptions& o, const HifiResult& r);

}  // namespace objscan::hifi::detail
