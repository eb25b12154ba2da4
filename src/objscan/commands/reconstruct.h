// `objscan reconstruct`'s options (and the Python module's reconstruct()):
// one table of the fast and the hifi pipeline's settings, defaults from the
// library's own options structs, to pipeline::ReconstructOptions or
// hifi::HifiOptions for a given source.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "objscan/commands/option_table.h"
#include "objscan/hifi/options.h"
#include "objscan/io/frame_source.h"
#include "objscan/pipeline/handheld.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/segment/mode.h"

namespace objscan::commands {

// objscan's version (the project's), for reports.
const char* version();

// The help of --color-camera (integrate, reconstruct).
inline constexpr std::string_view kColorCameraHelp =
    "register colour to depth: auto (the recording's colour camera where it says, kinect1 for raw Kinect v1 "
    "scans such as 7-Scenes, else none), none (already registered), kinect1 (raw Kinect v1: f 525 px, 2.5 cm "
    "baseline) or fx,fy,cx,cy,tx,ty,tz (colour intrinsics, depth-to-colour offset m)";

struct ReconstructSettings {
  std::string pipeline = "fast";  // fast (Choi 2016) or hifi (Choi 2015)
  std::string mode = "auto";      // auto (detected), stationary or handheld (pipeline/handheld.h)
  std::string odometry = "hybrid";
  double lambda = odometry::OdometryOptions{}.lambda_rgbd;
  double voxel = tsdf::TsdfOptions{}.voxel_size_m;
  double trunc = tracking::default_model_options().sdf_trunc_m;
  double model_scale = tracking::TrackerOptions{}.model_scale;
  double depth_max = tracking::PreprocessOptions{}.depth_max_m;
  double fps = 0.0;  // 0: assume tracking::kAssumedFrameRateHz for a scan without timestamps
  double recovery = tracking::TrackerOptions{}.recovery_s;
  bool no_relocalise = false;
  std::size_t max_frames = 0;
  int threads = 0;
  std::string color_camera = "auto";
  bool no_prefetch = false;
  bool no_mesh = false;
  bool anchor_gt = false;
  // hifi
  int fragment_frames = hifi::FragmentOptions{}.frames_per_fragment;
  int keyframe_interval = hifi::FragmentOptions{}.keyframe_interval;
  double scene_voxel = scene::SceneRegistrationOptions{}.voxel_size;
  std::string global = "ransac";
  double loop_min_overlap = scene::SceneRegistrationOptions{}.min_information_ratio;
  std::uint64_t seed = 0;
  bool no_resume = false;
  // handheld
  double object_voxel = pipeline::HandheldOptions{}.voxel_size_m;
  double object_lambda = pipeline::HandheldOptions{}.lambda_rgbd;
  std::string glove;       // "r,g,b" or "#rrggbb": the gloves' colour (empty: bare hands)
  std::string save_masks;  // folder for each frame's mask (empty: none)

  static std::span<const Option<ReconstructSettings>> options();
  // The options for `source` (its colour camera decides --color-camera
  // auto), or for no source (colour taken as registered: to check options
  // before a scan is read). Throw InvalidArgument naming the option.
  pipeline::ReconstructOptions fast_options(const io::FrameSource* source = nullptr) const;
  hifi::HifiOptions hifi_options(const io::FrameSource* source = nullptr) const;
  pipeline::HandheldOptions handheld_options() const;
  // Every option's check, then the chosen pipeline's options' check().
  void check() const;
};

// The mode a reconstruction runs in: --mode, or for auto the detector's
// decision (segment/mode.h, which reads the scan's first seconds), and the
// evidence for report.json's "mode".
struct ModeDecision {
  segment::ScanMode mode = segment::ScanMode::kStationary;
  nlohmann::json report;  // {"requested", "used", "evidence" (auto only)}
};
ModeDecision decide_mode(const ReconstructSettings& settings, io::FrameSource& source);

// The fast or handheld pipeline on `source` in the decided mode, with the
// decision in report.json.
pipeline::ReconstructResult reconstruct_fast(const ReconstructSettings& settings, io::FrameSource& source,
                                             const ModeDecision& mode, const std::filesystem::path& outdir,
                                             const pipeline::FrameCallback& on_frame = {});

// "r,g,b" (0-255) or "#rrggbb"; throws InvalidArgument naming --glove.
Rgb8 parse_color(const std::string& text);

}  // namespace objscan::commands
