#include "objscan/commands/reconstruct.h"

#include <array>
#include <cstdio>

#include <fmt/format.h>

namespace objscan::commands {

#ifndef OBJSCAN_VERSION
#define OBJSCAN_VERSION "unknown"
#endif

const char* version() { return OBJSCAN_VERSION; }

std::span<const Option<ReconstructSettings>> ReconstructSettings::options() {
  using S = ReconstructSettings;
  static const std::array<Option<S>, 28> kOptions{{
      {"pipeline",
       "fast (frame-to-model tracking, Choi 2016) or hifi (fragments, loop closure, global optimisation, Choi 2015)",
       &S::pipeline, one_of("fast|hifi")},
      {"mode",
       "auto (detected from the first seconds), stationary (the camera moves around the object) or handheld (a "
       "still camera, the object turned in the hands: the object's pixels only, its own fine model)",
       &S::mode, one_of("auto|stationary|handheld")},
      {"odometry", "objective: hybrid (eq. 1), icp, rgbd", &S::odometry},
      {"lambda", "weight of the photometric term in eq. (1), on unitless (scale-normalised) residuals", &S::lambda},
      {"voxel", "voxel size, metres", &S::voxel},
      {"trunc", "TSDF truncation distance, metres", &S::trunc},
      {"model_scale", "raycast model resolution / frame resolution (ICP's model)", &S::model_scale},
      {"depth_max", "ignore depth beyond this, metres", &S::depth_max},
      {"fps",
       "frame rate of a scan without timestamps, frames per second (0: assume 5, the slowest common recorder, so "
       "that motion limits never reject a hand's motion between two frames)",
       &S::fps, kNonNegative},
      {"recovery",
       "seconds of failed frames (odometry from the last good pose, then relocalisation against the model) before "
       "the scan is reported lost",
       &S::recovery, kNonNegative},
      {"no_relocalise", "recover only by odometry from the last good pose (no global search against the model)",
       &S::no_relocalise},
      {"max_frames", "stop after this many frames (0 = all)", &S::max_frames},
      {"threads", "worker threads (0 = all cores)", &S::threads},
      {"color_camera", kColorCameraHelp, &S::color_camera},
      {"no_prefetch", "decode frames on the tracking thread (no pipelined I/O)", &S::no_prefetch},
      {"no_mesh", "skip mesh extraction (trajectory and report only)", &S::no_mesh},
      {"anchor_gt", "start at the first frame's ground-truth pose: mesh and trajectory in the ground truth's frame",
       &S::anchor_gt},
      {"fragment_frames", "hifi: frames per fragment", &S::fragment_frames},
      {"keyframe_interval", "hifi: every k-th frame of a fragment is a keyframe", &S::keyframe_interval},
      {"scene_voxel", "hifi: voxel of fragment registration, metres", &S::scene_voxel},
      {"global", "hifi: global registration of fragment pairs: ransac, fgr", &S::global, one_of("ransac|fgr")},
      {"loop_min_overlap",
       "hifi: accept a global registration of two fragments (a loop closure, or a border where tracking was lost) "
       "if its inliers are at least this share of the smaller fragment's points (Open3D: 0.3)",
       &S::loop_min_overlap},
      {"seed", "hifi: seed of RANSAC / FGR", &S::seed},
      {"no_resume", "hifi: redo every stage (else reuse outputs that match input and options)", &S::no_resume},
      {"object_voxel", "handheld: voxel size of the object's model, metres (truncation 5 voxels)", &S::object_voxel,
       kPositive},
      {"object_lambda",
       "handheld: weight of the photometric term (lower than --lambda: the object turns under the room's light)",
       &S::object_lambda, kNonNegative},
      {"glove", "handheld: the hands wear gloves of this colour, r,g,b or #rrggbb (default: bare skin)", &S::glove},
      {"save_masks", "handheld: write each frame's mask (object 255, hand 128) as DIR/NNNNNN.png", &S::save_masks},
  }};
  return kOptions;
}

pipeline::ReconstructOptions ReconstructSettings::fast_options(const io::FrameSource* source) const {
  check_values(*this, options());
  pipeline::ReconstructOptions o;
  tracking::TrackerOptions& t = o.tracker;
  t.odometry.method = odometry::parse_method(odometry);
  t.odometry.lambda_rgbd = lambda;
  t.preprocess.color_registration = source ? pipeline::color_registration_for(color_camera, *source)
                                           : tracking::color_registration_for(color_camera, true);
  t.tsdf.voxel_size_m = voxel;
  t.tsdf.sdf_trunc_m = trunc;
  t.model_scale = model_scale;
  t.frame_rate_hz = fps;
  t.recovery_s = recovery;
  t.relocalise = !no_relocalise;
  t.tsdf.depth_max_m = t.preprocess.depth_max_m = t.odometry.depth_max_m = depth_max;
  o.max_frames = max_frames;
  o.threads = threads;
  o.prefetch = !no_prefetch;
  o.write_mesh = !no_mesh;
  o.anchor_to_ground_truth = anchor_gt;
  o.version = version();
  return o;
}

hifi::HifiOptions ReconstructSettings::hifi_options(const io::FrameSource* source) const {
  const pipeline::ReconstructOptions f = fast_options(source);
  hifi::HifiOptions o;
  o.tracker = f.tracker;
  o.max_frames = f.max_frames;
  o.threads = f.threads;
  o.write_mesh = f.write_mesh;
  o.version = f.version;
  o.fragment.frames_per_fragment = fragment_frames;
  o.fragment.keyframe_interval = keyframe_interval;
  o.scene.voxel_size = scene_voxel;
  o.scene.min_information_ratio = loop_min_overlap;
  o.scene.global_method = scene::parse_global_method(global);
  o.scene.seed = seed;
  o.resume = !no_resume;
  return o;
}

pipeline::HandheldOptions ReconstructSettings::handheld_options() const {
  check_values(*this, options());
  pipeline::HandheldOptions o;
  o.voxel_size_m = object_voxel;
  o.lambda_rgbd = object_lambda;
  if (!glove.empty()) o.segment.glove = parse_color(glove);
  o.save_masks = save_masks;
  return o;
}

void ReconstructSettings::check() const {
  if (pipeline == "hifi")
    hifi_options().check();
  else
    fast_options().check();
  handheld_options().check();
}

Rgb8 parse_color(const std::string& text) {
  const auto bad = [&] {
    return InvalidArgument(fmt::format("glove must be r,g,b (0-255) or #rrggbb (got \"{}\")", text));
  };
  int c[3] = {0, 0, 0};
  if (text.size() == 7 && text[0] == '#') {
    for (int i = 0; i < 3; ++i) {
      const std::string hex = text.substr(static_cast<std::size_t>(1 + 2 * i), 2);
      if (hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) throw bad();
      c[i] = std::stoi(hex, nullptr, 16);
    }
  } else {
    char tail = 0;
    if (std::sscanf(text.c_str(), "%d,%d,%d%c", &c[0], &c[1], &c[2], &tail) != 3) throw bad();
    for (const int v : c)
      if (v < 0 || v > 255) throw bad();
  }
  return {static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]), static_cast<std::uint8_t>(c[2])};
}

ModeDecision decide_mode(const ReconstructSettings& settings, io::FrameSource& source) {
  ModeDecision d;
  d.report["requested"] = settings.mode;
  if (settings.mode == "auto") {
    const segment::ModeEvidence e = segment::detect_mode(source);
    d.mode = e.mode;
    d.report["evidence"] = e.to_json();
  } else {
    d.mode = settings.mode == "handheld" ? segment::ScanMode::kHandheld : segment::ScanMode::kStationary;
  }
  d.report["used"] = segment::to_string(d.mode);
  return d;
}

pipeline::ReconstructResult reconstruct_fast(const ReconstructSettings& settings, io::FrameSource& source,
                                             const ModeDecision& mode, const std::filesystem::path& outdir,
                                             const pipeline::FrameCallback& on_frame) {
  pipeline::ReconstructOptions o = settings.fast_options(&source);
  o.report_extra["mode"] = mode.report;
  if (mode.mode == segment::ScanMode::kHandheld)
    return pipeline::reconstruct_handheld(source, o, settings.handheld_options(), outdir, on_frame);
  return pipeline::reconstruct(source, o, outdir, on_frame);
}

}  // namespace objscan::commands
