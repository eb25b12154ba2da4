// `objscan integrate` (and the Python module's integrate()): TSDF fusion of
// a scan at known poses, its coloured mesh, the report and raycast previews.
// Poses: `poses` (TUM or Redwood .log; TUM matched to frames by timestamp
// when the scan has them, else by frame number), or the scan's own ground
// truth. Frames without a pose are skipped and counted. Colour is first
// registered to depth where the scan's is not (color_camera, as reconstruct).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "objscan/commands/option_table.h"
#include "objscan/core/geometry.h"
#include "objscan/io/frame_source.h"
#include "objscan/tsdf/options.h"

namespace objscan::commands {

struct IntegrateSettings {
  std::string poses;    // world_from_camera trajectory file; empty: the scan's own poses
  std::string preview;  // folder for raycast views, or empty
  double voxel = tsdf::TsdfOptions{}.voxel_size_m;
  double trunc = tsdf::TsdfOptions{}.sdf_trunc_m;
  double depth_max = tsdf::TsdfOptions{}.depth_max_m;
  double depth_min = tsdf::TsdfOptions{}.depth_min_m;
  bool projective = !tsdf::TsdfOptions{}.point_to_plane;
  std::string color_camera = "auto";
  double max_dt = 0.02;  // TUM poses: largest |t_frame - t_pose| of a match, s
  std::size_t max_frames = 0;
  int threads = 0;

  static std::span<const Option<IntegrateSettings>> options();
  tsdf::TsdfOptions tsdf_options() const;
  // Every option's check, then the TSDF options' check().
  void check() const;
};

struct IntegrateResult {
  TriangleMesh mesh;
  nlohmann::json report;  // what <mesh>.report.json holds
  std::size_t frames = 0, skipped_no_pose = 0, unreadable = 0;
  std::size_t blocks = 0;
  double memory_mb = 0.0;
};

// Called after each frame read: frames read so far and TSDF blocks.
using IntegrateProgress = std::function<void(std::size_t frames_read, std::size_t blocks)>;

// Fuses `source` (its frames from where it stands) and extracts the mesh.
// With `output` (a .ply path; its folder is created first, so a path that
// cannot be written fails before the work) writes the mesh there and the
// report beside it (<output>.report.json), atomically. Throws
// InvalidArgument for bad settings or when no frame could be integrated.
IntegrateResult integrate(io::FrameSource& source, const IntegrateSettings& settings,
                          const std::filesystem::path& output = {}, const IntegrateProgress& on_frame = {});

}  // namespace objscan::commands
