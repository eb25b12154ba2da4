// objscan reconstruct: the fast pipeline (pipeline/reconstruct.h) on any scan
// io reads: frame-to-model tracking with the hybrid odometry of eq. (1) of
// Choi et al. 2016, TSDF fusion, a coloured mesh, the trajectory and a
// report. Exit 0 when tracking held; 3 when the scan was lost (one line
// saying at which frame and why; no mesh.ply is written, mesh.partial.ply
// holds what was fused before).
#include "objscan/pipeline/reconstruct.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"
#include "reconstruct_hifi.h"
#include "subcommands.h"
#include "version.h"

namespace objscan::cli {

namespace {

constexpr int kExitLost = 3;

// --json-progress: {"progress": {"done": N, "total": M, "status": "tracking"}}
// lines on stdout, at most five a second (and the last one).
class JsonProgress {
 public:
  JsonProgress(bool on, std::optional<std::size_t> total) : on_(on), total_(total) {}
  void update(std::size_t done, const std::string& status, bool last = false) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!last && now - printed_ < std::chrono::milliseconds(200)) return;
    printed_ = now;
    nlohmann::json p = {{"done", done}, {"status", status}};
    p["total"] = total_ ? nlohmann::json(*total_) : nlohmann::json(nullptr);
    fmt::print("{}\n", nlohmann::json{{"progress", p}}.dump());
    std::fflush(stdout);
  }

 private:
  bool on_;
  std::optional<std::size_t> total_;
  std::chrono::steady_clock::time_point printed_{};
};

struct ReconstructArgs {
  std::string scan;
  std::string output;
  std::string method = "hybrid";
  std::string format = "auto";
  std::string intrinsics;
  std::string color_camera = "auto";
  double voxel_m = tsdf::TsdfOptions{}.voxel_size_m;
  double trunc_m = tracking::default_model_options().sdf_trunc_m;
  double depth_max_m = 3.0;
  double lambda_rgbd = odometry::OdometryOptions{}.lambda_rgbd;
  double model_scale = tracking::TrackerOptions{}.model_scale;
  double fps = 0.0;  // frames per second of a scan without timestamps (0: assume tracking::kAssumedFrameRateHz)
  double recovery_s = tracking::TrackerOptions{}.recovery_s;
  bool no_relocalise = false;
  std::size_t max_frames = 0;
  int threads = 0;
  bool json = false;
  bool json_progress = false;  // one JSON line per progress update on stdout (objscan record's jobs read them)
  bool no_prefetch = false;
  bool no_mesh = false;
  bool anchor_gt = false;
  FrameSelectionArgs frames;
  // --pipeline hifi (hifi/reconstruct.h)
  std::string pipeline = "fast";
  int fragment_frames = hifi::FragmentOptions{}.frames_per_fragment;
  int keyframe_interval = hifi::FragmentOptions{}.keyframe_interval;
  double scene_voxel_m = scene::SceneRegistrationOptions{}.voxel_size;
  double loop_min_overlap = scene::SceneRegistrationOptions{}.min_information_ratio;
  std::string global_method = "ransac";
  std::uint64_t seed = 0;
  bool no_resume = false;
};

pipeline::ReconstructOptions make_options(const ReconstructArgs& a, bool color_registered) {
  pipeline::ReconstructOptions o;
  tracking::TrackerOptions& t = o.tracker;
  t.odometry.method = odometry::parse_method(a.method);
  t.odometry.lambda_rgbd = a.lambda_rgbd;
  t.preprocess.color_registration = tracking::color_registration_for(a.color_camera, color_registered);
  t.tsdf.voxel_size_m = a.voxel_m;
  t.tsdf.sdf_trunc_m = a.trunc_m;
  t.model_scale = a.model_scale;
  t.frame_rate_hz = a.fps;
  t.recovery_s = a.recovery_s;
  t.relocalise = !a.no_relocalise;
  t.tsdf.depth_max_m = t.preprocess.depth_max_m = t.odometry.depth_max_m = a.depth_max_m;
  o.max_frames = a.max_frames;
  o.threads = a.threads;
  o.prefetch = !a.no_prefetch;
  o.write_mesh = !a.no_mesh;
  o.anchor_to_ground_truth = a.anchor_gt;
  o.version = kVersion;
  return o;
}

hifi::HifiOptions make_hifi_options(const ReconstructArgs& a, bool color_registered) {
  const pipeline::ReconstructOptions f = make_options(a, color_registered);
  hifi::HifiOptions o;
  o.tracker = f.tracker;
  o.max_frames = f.max_frames;
  o.threads = f.threads;
  o.write_mesh = f.write_mesh;
  o.version = f.version;
  o.fragment.frames_per_fragment = a.fragment_frames;
  o.fragment.keyframe_interval = a.keyframe_interval;
  o.scene.voxel_size = a.scene_voxel_m;
  o.scene.min_information_ratio = a.loop_min_overlap;
  o.scene.global_method = scene::parse_global_method(a.global_method);
  o.scene.seed = a.seed;
  o.resume = !a.no_resume;
  return o;
}

void print_summary(const pipeline::ReconstructResult& r, const std::string& outdir) {
  const pipeline::StageMedians& m = r.medians;
  fmt::print("{}: {} of {} frames tracked, {:.1f} frames/s ({} unreadable, {} rejected)\n", pipeline::to_string(r.status),
             r.frames_tracked, r.frames_read, r.frames_per_second, r.frames_unreadable, r.frames_rejected);
  for (const tracking::Gap& g : r.gaps)
    fmt::print("gap: frames {}-{} ({} frames, {:.2f} s) skipped, not fused ({}: {}); tracking resumed\n", g.first_index,
               g.last_index, g.frames, g.seconds, tracking::to_string(g.reason), g.detail);
  if (r.unfinished_gap)
    fmt::print("gap: frames {}-{} at the end skipped, not fused ({}: {}); the scan ended before tracking resumed\n",
               r.unfinished_gap->first_index, r.unfinished_gap->last_index, tracking::to_string(r.unfinished_gap->reason),
               r.unfinished_gap->detail);
  fmt::print("median ms per frame: read {:.1f} (decode {:.1f}), preprocess {:.1f}, prepare {:.1f}, odometry {:.1f}, "
             "integrate {:.1f}, raycast {:.1f}; frame {:.1f}\n",
             m.read_ms, m.decode_ms, m.preprocess_ms, m.prepare_ms, m.odometry_ms, m.integrate_ms, m.raycast_ms,
             m.frame_ms);
  if (!r.mesh_path.empty())
    fmt::print("mesh: {} ({} vertices, {} triangles)\n", r.mesh_path.string(), r.mesh_vertices, r.mesh_triangles);
  fmt::print("trajectory: {0}/trajectory.txt, {0}/trajectory.log; report: {0}/report.json\n", outdir);
}

void run(const ReconstructArgs& a) {
  io::SourceOptions so;
  so.format = io::parse_source_format(a.format);
  if (!a.intrinsics.empty()) so.intrinsics_file = a.intrinsics;
  // Preprocessing makes the intensity from the colour (once registered,
  // where the sensor needs it): the reader need not.
  so.compute_intensity = false;
  so.frames = a.frames.selection();
  // Bad options are reported before the scan is read.
  if (a.pipeline == "hifi")
    make_hifi_options(a, true).check();
  else
    make_options(a, true).check();
  const auto src = io::open_frame_source(a.scan, so);
  if (a.pipeline == "hifi") {
    if (auto lost = run_hifi(*src, a.output, make_hifi_options(a, src->color_registered()), a.json))
      throw ExitWith{kExitLost, *lost};
    return;
  }
  const pipeline::ReconstructOptions options = make_options(a, src->color_registered());
  const auto total = a.max_frames ? std::optional<std::size_t>(a.max_frames) : src->frame_count();
  Progress progress("frames", total);
  if (a.json_progress) progress.set_enabled(false);
  JsonProgress json_progress(a.json_progress, total);
  const pipeline::ReconstructResult r =
      pipeline::reconstruct(*src, options, a.output, [&](const tracking::FrameReport& f, std::size_t done) {
        progress.update(done, tracking::to_string(f.state));
        json_progress.update(done, tracking::to_string(f.state));
      });
  progress.finish();
  json_progress.update(r.frames_read, pipeline::to_string(r.status), true);
  if (a.json)
    fmt::print("{}\n", r.report.dump(2));
  else
    print_summary(r, a.output);
  if (!r.success)
    throw ExitWith{kExitLost, fmt::format("{}: tracking lost at frame {} ({}: {}); no mesh.ply written, see {}/report.json",
                                          a.scan, r.loss->frame_index, tracking::to_string(r.loss->reason),
                                          r.loss->detail, a.output)};
}

}  // namespace

void add_reconstruct(CLI::App& sub) {
  auto a = std::make_shared<ReconstructArgs>();
  sub.add_option("scan", a->scan, "the scan (Redwood zip or folder, TUM, 7-Scenes, Open3D layout, .oni)")->required();
  sub.add_option("-o,--output", a->output, "output folder: mesh.ply, trajectory.txt/.log, report.json")->required();
  sub.add_option("--odometry", a->method, "objective: hybrid (eq. 1), icp, rgbd")->capture_default_str();
  sub.add_option("--lambda", a->lambda_rgbd, "weight of the photometric term in eq. (1), on unitless (scale-normalised) residuals")
      ->capture_default_str();
  sub.add_option("--voxel", a->voxel_m, "voxel size, metres")->capture_default_str();
  sub.add_option("--trunc", a->trunc_m, "TSDF truncation distance, metres")->capture_default_str();
  sub.add_option("--model-scale", a->model_scale, "raycast model resolution / frame resolution (ICP's model)")
      ->capture_default_str();
  sub.add_option("--depth-max", a->depth_max_m, "ignore depth beyond this, metres")->capture_default_str();
  sub.add_option("--fps", a->fps,
                 "frame rate of a scan without timestamps, frames per second (0: assume 5, the slowest common "
                 "recorder, so that motion limits never reject a hand's motion between two frames)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_option("--recovery", a->recovery_s,
                 "seconds of failed frames (odometry from the last good pose, then relocalisation against the model) "
                 "before the scan is reported lost")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_flag("--no-relocalise", a->no_relocalise,
               "recover only by odometry from the last good pose (no global search against the model)");
  sub.add_option("--max-frames", a->max_frames, "stop after this many frames (0 = all)")->capture_default_str();
  add_frame_selection(sub, a->frames);
  sub.add_option("--threads", a->threads, "worker threads (0 = all cores)")->capture_default_str();
  sub.add_option("--format", a->format, "scan layout: auto, redwood, tum, 7scenes, open3d, oni")->capture_default_str();
  sub.add_option("--intrinsics", a->intrinsics, "intrinsics file (Open3D JSON or 3x3 K), overriding the scan's");
  sub.add_option("--color-camera", a->color_camera, std::string(kColorCameraHelp))->capture_default_str();
  sub.add_flag("--json", a->json, "print report.json instead of the summary");
  sub.add_flag("--json-progress", a->json_progress,
               "print progress as JSON lines on stdout ({\"progress\": {\"done\", \"total\", \"status\"}}) "
               "instead of the terminal's progress bar");
  sub.add_flag("--no-prefetch", a->no_prefetch, "decode frames on the tracking thread (no pipelined I/O)");
  sub.add_flag("--no-mesh", a->no_mesh, "skip mesh extraction (trajectory and report only)");
  sub.add_flag("--anchor-gt", a->anchor_gt,
               "start at the first frame's ground-truth pose: mesh and trajectory in the ground truth's frame");
  sub.add_option("--pipeline", a->pipeline,
                 "fast (frame-to-model tracking, Choi 2016) or hifi (fragments, loop closure, global optimisation, "
                 "Choi 2015)")
      ->check(CLI::IsMember({"fast", "hifi"}))
      ->capture_default_str();
  sub.add_option("--fragment-frames", a->fragment_frames, "hifi: frames per fragment")->capture_default_str();
  sub.add_option("--keyframe-interval", a->keyframe_interval, "hifi: every k-th frame of a fragment is a keyframe")
      ->capture_default_str();
  sub.add_option("--scene-voxel", a->scene_voxel_m, "hifi: voxel of fragment registration, metres")
      ->capture_default_str();
  sub.add_option("--global", a->global_method, "hifi: global registration of fragment pairs: ransac, fgr")
      ->check(CLI::IsMember({"ransac", "fgr"}))
      ->capture_default_str();
  sub.add_option("--loop-min-overlap", a->loop_min_overlap,
                 "hifi: accept a global registration of two fragments (a loop closure, or a border where tracking "
                 "was lost) if its inliers are at least this share of the smaller fragment's points (Open3D: 0.3)")
      ->capture_default_str();
  sub.add_option("--seed", a->seed, "hifi: seed of RANSAC / FGR")->capture_default_str();
  sub.add_flag("--no-resume", a->no_resume, "hifi: redo every stage (else reuse outputs that match input and options)");
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
