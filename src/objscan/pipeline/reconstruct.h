// The fast reconstruction pipeline of Choi et al. 2016, sec. 4: frame-to-model
// tracking with the hybrid odometry of eq. (1) and volumetric integration,
// from any scan io reads to a coloured mesh, a trajectory and a report that
// says whether tracking held, and if not where and why it was lost.
//
// Outputs in outdir (each written atomically, core/atomic_file.h):
//   mesh.ply          the coloured mesh (binary PLY), only if tracking held;
//   mesh.partial.ply  instead, when the scan was lost: what was fused before;
//   trajectory.txt    the accepted poses, TUM format (world = first camera);
//   trajectory.log    the same, Redwood / Open3D .log (by frame index);
//   frames.csv        the tracker's signals per frame (tracking/frame_log.h);
//   report.json       status success | partial | lost, frames, lost_at and
//                     reason, the gaps tracking resumed after, per-stage
//                     median ms, frames/s, options, version, input.
// Status: success when every frame was tracked or tracking resumed after
// each gap; partial when the scan ended while tracking was being recovered
// (its last frames are not fused; the mesh is mesh.ply), unless those are
// more than the tracked ones; lost when recovery failed for
// TrackerOptions::recovery_s (mesh.partial.ply, exit 3).
// report.json is written last; a stale mesh.ply (mesh.partial.ply) of an
// earlier run is removed when this one is lost (succeeds).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/core/trajectory.h"
#include "objscan/io/frame_source.h"
#include "objscan/pipeline/prefetch.h"
#include "objscan/tracking/tracker.h"

namespace objscan::pipeline {

// Sets tracker.frame_rate_hz for a source without timestamps (to
// `assumed_hz` unless it is set already: tracking::kAssumedFrameRateHz;
// --fps states the true rate); returns how frame times are known, for the
// report ("timestamps", "assumed 5 Hz" or "stated 30 Hz").
std::string set_frame_times(tracking::TrackerOptions& tracker, const io::FrameSource& source,
                            double assumed_hz = tracking::kAssumedFrameRateHz);

// The colour registration a --color-camera value names for `source`
// (tracking::color_registration_for): "auto" registers the colour of a
// source that is not registered to depth with the colour camera the source
// describes (FrameSource::color_camera(): RealSense bags, .sens), else with
// Kinect v1's nominal one (7-Scenes).
tracking::ColorRegistration color_registration_for(const std::string& text, const io::FrameSource& source);

struct ReconstructOptions {
  tracking::TrackerOptions tracker;  // odometry, preprocessing, TSDF, validation, recovery
  std::size_t max_frames = 0;        // stop after this many frames (0 = all)
  int threads = 0;                   // worker threads (0 = all cores)
  bool prefetch = true;              // decode frames on a thread of their own (pipelined I/O)
  bool write_mesh = true;            // extract and write the mesh (mesh.ply / mesh.partial.ply)
  std::string version = "unknown";   // objscan's version, for the report
  // Start at the first frame's ground-truth pose (where the scan has one), so
  // that mesh and trajectory are in the ground truth's world frame (for
  // evaluation against a reference model); otherwise the world is the first camera.
  bool anchor_to_ground_truth = false;
  // Merged into report.json (the mode decision of a handheld scan).
  nlohmann::json report_extra = nlohmann::json::object();

  // Throws InvalidArgument naming the field (tracker options included).
  void check() const;
};

// Median wall time per frame of each stage, milliseconds.
struct StageMedians {
  double read_ms = 0.0;        // waiting for the next decoded frame (decode itself if not prefetched)
  double decode_ms = 0.0;      // the reader's FrameSource::next (overlapped when prefetched)
  double segment_ms = 0.0;     // the reader's FrameFilter (handheld: segmentation), where there is one
  double preprocess_ms = 0.0;
  double prepare_ms = 0.0;
  double odometry_ms = 0.0;
  double integrate_ms = 0.0;
  double raycast_ms = 0.0;
  double frame_ms = 0.0;       // the whole per-frame loop
};

enum class Status {
  kSuccess,  // every frame tracked, or tracking resumed after each gap
  kPartial,  // the scan ended while tracking was being recovered: its last frames (fewer than the tracked) are not fused
  kLost,     // recovery failed: the rest of the scan is not fused
};
const char* to_string(Status status);

struct ReconstructResult {
  Status status = Status::kLost;
  bool success = false;              // status is not lost: the mesh is whole (mesh.ply)
  std::size_t frames_read = 0;       // frames decoded (tracked, rejected or unreadable)
  std::size_t frames_tracked = 0;    // accepted and fused
  std::size_t frames_unreadable = 0; // FrameSource kBadFrame
  std::size_t frames_rejected = 0;   // failed validation (recovered or not)
  std::optional<tracking::LossInfo> loss;  // where and why, if lost
  std::vector<tracking::Gap> gaps;   // frames rejected before tracking resumed, in order
  std::optional<tracking::Gap> unfinished_gap;  // partial: the frames rejected at the end
  std::string frame_times;           // how frame times were known (set_frame_times)
  Trajectory trajectory;             // the accepted poses
  StageMedians medians;
  double frames_per_second = 0.0;    // frames_read / wall time of the frame loop (I/O included)
  double loop_s = 0.0;               // wall time of the frame loop
  double mesh_s = 0.0;               // mesh extraction and writing
  std::size_t mesh_vertices = 0, mesh_triangles = 0;
  std::size_t blocks = 0;            // TSDF blocks allocated
  std::filesystem::path mesh_path;   // the mesh written (mesh.ply, mesh.partial.ply or empty)
  nlohmann::json report;             // what report.json holds
};

// Called after every frame (for progress): the frame's report and frames read so far.
using FrameCallback = std::function<void(const tracking::FrameReport&, std::size_t frames_read)>;

// Creates outdir (and its parents) if missing; throws IoError naming it if it
// cannot. Shared by the fast and the hifi pipeline.
void create_output_folder(const std::filesystem::path& outdir);
// The mesh's file name in an output folder: mesh.ply for a whole
// reconstruction, mesh.partial.ply for a lost one (never both: a run removes
// the other). Shared by the fast and the hifi pipeline.
const char* mesh_file_name(bool whole);

// Reconstructs `source` into outdir (created if missing). Throws for bad
// options and unreadable input; tracking loss is a result, not an error.
// A filter changes each frame before tracking (prefetch.h); its report()
// is report.json's "segmentation".
ReconstructResult reconstruct(io::FrameSource& source, const ReconstructOptions& options,
                              const std::filesystem::path& outdir, const FrameCallback& on_frame = {},
                              FrameFilter* filter = nullptr);

}  // namespace objscan::pipeline
