#include "objscan/commands/reconstruct.h"

#include <array>

namespace objscan::commands {

#ifndef OBJSCAN_VERSION
#define OBJSCAN_VERSION "unknown"
#endif

const char* version() { return OBJSCAN_VERSION; }

std::span<const Option<ReconstructSettings>> ReconstructSettings::options() {
  using S = ReconstructSettings;
  static const std::array<Option<S>, 23> kOptions{{
      {"pipeline",
       "fast (frame-to-model tracking, Choi 2016) or hifi (fragments, loop closure, global optimisation, Choi 2015)",
       &S::pipeline, one_of("fast|hifi")},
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

void ReconstructSettings::check() const {
  if (pipeline == "hifi")
    hifi_options().check();
  else
    fast_options().check();
}

}  // namespace objscan::commands
