// objscan integrate: TSDF fusion of a scan at known poses (tsdf module), and
// its coloured mesh (marching cubes) as binary PLY:
//   mesh.ply              the mesh;
//   mesh.report.json      options, counts, memory and timings, to reproduce it;
//   --preview DIR         raycast views of the volume (colour | shaded normals)
//                         from 4 of the frames' poses and one 1.5 m behind the middle one.
// Colour is registered to depth first where the scan's is not (raw Kinect v1,
// 7-Scenes; --color-camera, as objscan reconstruct).
// Poses: --poses (TUM or Redwood .log; TUM matched to frames by timestamp when
// the scan has them, else by frame index), or the scan's own ground truth
// (7-Scenes pose files, a Redwood .gt.log sidecar). Frames without a pose are
// skipped and counted.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/report.h"
#include "objscan/tracking/color_registration.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tsdf/preview.h"
#include "objscan/tsdf/volume.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct IntegrateArgs {
  std::string scan;
  std::string poses;
  std::string output;
  std::string preview;  // folder for raycast views, or empty
  tsdf::TsdfOptions tsdf;
  std::string color_camera = "auto";  // tracking::color_registration_for
  double max_dt_s = 0.02;  // TUM poses: largest |t_frame - t_pose| of a match
  std::size_t max_frames = 0;
  int threads = 0;
  FrameSelectionArgs frames;
};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Poses by frame: by index, or by nearest timestamp.
class PoseLookup {
 public:
  PoseLookup(Trajectory traj, bool by_time, double max_dt_s)
      : traj_(std::move(traj)), by_time_(by_time), max_dt_s_(max_dt_s) {
    if (by_time_)
      std::sort(traj_.begin(), traj_.end(), [](const StampedPose& a, const StampedPose& b) {
        return a.timestamp_s < b.timestamp_s;
      });
    else
      for (std::size_t i = 0; i < traj_.size(); ++i) by_index_[traj_[i].index] = i;
  }
  std::optional<Pose> find(const RgbdFrame& f) const {
    if (!by_time_) {
      const auto it = by_index_.find(f.index);
      if (it == by_index_.end()) return std::nullopt;
      return traj_[it->second].world_from_camera;
    }
    const auto it = std::lower_bound(traj_.begin(), traj_.end(), f.timestamp_s,
                                     [](const StampedPose& p, double t) { return p.timestamp_s < t; });
    const StampedPose* best = nullptr;
    if (it != traj_.end()) best = &*it;
    if (it != traj_.begin() && (best == nullptr || f.timestamp_s - std::prev(it)->timestamp_s < best->timestamp_s - f.timestamp_s))
      best = &*std::prev(it);
    if (best == nullptr || std::abs(best->timestamp_s - f.timestamp_s) > max_dt_s_) return std::nullopt;
    return best->world_from_camera;
  }
  std::string_view rule() const { return by_time_ ? "nearest timestamp" : "frame index"; }

 private:
  Trajectory traj_;
  bool by_time_;
  double max_dt_s_;
  std::unordered_map<std::int64_t, std::size_t> by_index_;
};

struct Totals {
  std::size_t frames = 0, skipped_no_pose = 0, bad_frames = 0, blocks_touched = 0;
  double read_ms = 0, allocate_ms = 0, prepare_ms = 0, fuse_ms = 0;
  std::vector<Pose> poses;  // of the fused frames, in order
};

nlohmann::json options_json(const tsdf::TsdfOptions& o) {
  return {{"voxel_size_m", o.voxel_size_m}, {"sdf_trunc_m", o.sdf_trunc_m}, {"depth_min_m", o.depth_min_m},
          {"depth_max_m", o.depth_max_m}, {"max_weight", o.max_weight}, {"point_to_plane", o.point_to_plane},
          {"contour_free_space_weight", o.contour_free_space_weight}, {"weight_dropoff", o.weight_dropoff},
          {"allocation_stride_px", o.allocation_stride_px}, {"max_blocks", o.max_blocks}};
}

std::optional<PoseLookup> pose_lookup(const IntegrateArgs& a, const io::FrameSource& src) {
  if (a.poses.empty()) {
    require(src.has_ground_truth(), "{} ({}) carries no poses: give --poses trajectory.txt|.log", a.scan,
            src.format_name());
    return std::nullopt;
  }
  const bool tum = io::detect_trajectory_format(a.poses) == io::TrajectoryFormat::kTum;
  return PoseLookup(io::read_trajectory(a.poses), tum && src.has_timestamps(), a.max_dt_s);
}


// Reads and fuses every frame with a pose.
Totals fuse_all(const IntegrateArgs& a, io::FrameSource& src, const std::optional<PoseLookup>& lookup,
                tracking::ColorRegistrar& registrar, tsdf::TsdfVolume& volume) {
  Totals t;
  Progress progress("frames", a.max_frames ? std::optional<std::size_t>(a.max_frames) : src.frame_count());
  RgbdFrame frame;
  for (std::size_t seen = 0; a.max_frames == 0 || seen < a.max_frames; ++seen) {
    auto t0 = Clock::now();
    const io::FrameStatus status = src.next(frame);
    t.read_ms += ms_since(t0);
    if (status == io::FrameStatus::kEnd) break;
    if (status == io::FrameStatus::kBadFrame) {
      ++t.bad_frames;
      continue;
    }
    const std::optional<Pose> pose = lookup ? lookup->find(frame) : frame.world_from_camera_gt;
    if (!pose) {
      ++t.skipped_no_pose;
      continue;
    }
    t0 = Clock::now();
    registrar.apply(src.camera(), frame);
    t.read_ms += ms_since(t0);  // reading includes the colour's registration
    const tsdf::IntegrateStats s = volume.integrate(frame, src.camera(), *pose);
    t.allocate_ms += s.allocate_ms;
    t.prepare_ms += s.prepare_ms;
    t.fuse_ms += s.integrate_ms;
    t.blocks_touched += s.blocks_touched;
    t.poses.push_back(*pose);
    ++t.frames;
    progress.update(seen + 1, fmt::format("{} blocks", volume.num_blocks()));
  }
  progress.finish();
  return t;
}

// Raycast views of the volume into `dir`: view_<frame>.png from 4 of the
// fused poses, overview.png from 1.5 m behind the middle pose.
void write_previews(const fs::path& dir, const tsdf::TsdfVolume& volume, const PinholeCamera& camera,
                    const std::vector<Pose>& poses) {
  fs::create_directories(dir);
  tsdf::RaycastMaps maps;
  tsdf::RaycastOptions ro;
  ro.depth_max_m = volume.options().depth_max_m + 1.5;
  for (std::size_t k = 0; k < 4; ++k) {
    const std::size_t i = k * (poses.size() - 1) / 3;
    volume.raycast(camera, poses[i], maps, ro);
    io::write_png_rgb(dir / fmt::format("view_{:04d}.png", i), tsdf::preview_image(maps));
  }
  const Pose behind = poses[poses.size() / 2] * Eigen::Translation3d(0.0, 0.0, -1.5);
  volume.raycast(camera, behind, maps, ro);
  io::write_png_rgb(dir / "overview.png", tsdf::preview_image(maps));
}

void run(const IntegrateArgs& a) {
  require(!a.output.empty(), "integrate: give the output mesh with -o mesh.ply");
  require(fs::path(a.output).extension() == ".ply", "-o {}: the mesh must be a .ply file", a.output);
  // The output's folder now, not after the fusion: a path that cannot be
  // written fails before the work.
  if (const fs::path dir = fs::path(a.output).parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    require(!ec, "-o {}: cannot create the folder {}: {}", a.output, dir.string(), ec.message());
  }
  const ThreadLimit limit(a.threads);
  io::SourceOptions so;
  so.compute_intensity = false;
  so.load_ground_truth = a.poses.empty();
  so.frames = a.frames.selection();
  const auto src = io::open_frame_source(a.scan, so);
  const std::optional<PoseLookup> lookup = pose_lookup(a, *src);
  const tracking::ColorRegistration registration = tracking::color_registration_for(a.color_camera, src->color_registered());
  tracking::ColorRegistrar registrar(registration, a.tsdf.depth_min_m, a.tsdf.depth_max_m);
  tsdf::TsdfVolume volume(a.tsdf);
  const auto t_start = Clock::now();
  const Totals t = fuse_all(a, *src, lookup, registrar, volume);
  require(t.frames > 0, "{}: no frame could be integrated ({} without a pose, {} unreadable)", a.scan,
          t.skipped_no_pose, t.bad_frames);
  auto t0 = Clock::now();
  const TriangleMesh mesh = volume.extract_mesh();
  const double mesh_ms = ms_since(t0);
  t0 = Clock::now();
  io::write_ply(a.output, mesh);
  const double write_ms = ms_since(t0);
  if (!a.preview.empty()) write_previews(a.preview, volume, src->camera(), t.poses);
  const double n = static_cast<double>(t.frames);
  const nlohmann::json report = {
      {"scan", a.scan}, {"format", src->format_name()}, {"poses", a.poses.empty() ? "scan ground truth" : a.poses},
      {"pose_matching", lookup ? std::string(lookup->rule()) : "per frame"}, {"options", options_json(a.tsdf)},
      {"color_registration", pipeline::color_registration_json(registration)},
      {"camera", src->camera().to_string()}, {"selection", pipeline::frame_selection_json(src->selection())},
      {"frames", {{"integrated", t.frames}, {"skipped_no_pose", t.skipped_no_pose}, {"unreadable", t.bad_frames}}},
      {"blocks", volume.num_blocks()}, {"memory_mb", static_cast<double>(volume.memory_bytes()) / 1e6},
      {"ms_per_frame",
       {{"read", t.read_ms / n}, {"allocate", t.allocate_ms / n}, {"prepare", t.prepare_ms / n}, {"fuse", t.fuse_ms / n}}},
      {"blocks_touched_per_frame", static_cast<double>(t.blocks_touched) / n},
      {"mesh", {{"vertices", mesh.vertices.size()}, {"triangles", mesh.triangles.size()}, {"extract_ms", mesh_ms},
                {"write_ms", write_ms}}},
      {"total_s", ms_since(t_start) / 1000.0}};
  fs::path report_path = a.output;
  report_path.replace_extension(".report.json");
  write_file_atomic(report_path, report.dump(2) + "\n");
  fmt::print("{}: {} frames fused ({} without a pose, {} unreadable), {} blocks, {:.0f} MB\n", a.scan, t.frames,
             t.skipped_no_pose, t.bad_frames, volume.num_blocks(), volume.memory_bytes() / 1e6);
  fmt::print("per frame: read {:.1f} ms, allocate {:.1f} ms, prepare {:.1f} ms, fuse {:.1f} ms; {:.0f} blocks touched\n",
             t.read_ms / n, t.allocate_ms / n, t.prepare_ms / n, t.fuse_ms / n, static_cast<double>(t.blocks_touched) / n);
  fmt::print("mesh: {} vertices, {} triangles in {:.0f} ms -> {} ({:.0f} ms); report {}\n", mesh.vertices.size(),
             mesh.triangles.size(), mesh_ms, a.output, write_ms, report_path.string());
}

}  // namespace

void add_integrate(CLI::App& sub) {
  auto a = std::make_shared<IntegrateArgs>();
  sub.add_option("scan", a->scan, "the scan (Redwood zip or folder, TUM, 7-Scenes, Open3D layout)")->required();
  sub.add_option("--poses", a->poses, "world_from_camera trajectory (TUM or .log); default: the scan's own poses");
  sub.add_option("-o,--output", a->output, "output mesh (.ply); a .report.json is written beside it")->required();
  sub.add_option("--preview", a->preview, "write raycast views (colour | shaded normals) as PNG into this folder");
  sub.add_option("--voxel", a->tsdf.voxel_size_m, "voxel size, metres")->capture_default_str();
  sub.add_option("--trunc", a->tsdf.sdf_trunc_m, "truncation distance, metres")->capture_default_str();
  sub.add_option("--depth-max", a->tsdf.depth_max_m, "ignore depth beyond this, metres")->capture_default_str();
  sub.add_option("--depth-min", a->tsdf.depth_min_m, "ignore depth below this, metres")->capture_default_str();
  sub.add_flag("!--projective", a->tsdf.point_to_plane,
               "fuse the projective distance d - z (as Open3D) instead of the point-to-plane distance");
  sub.add_option("--color-camera", a->color_camera, std::string(kColorCameraHelp))->capture_default_str();
  sub.add_option("--max-dt", a->max_dt_s, "TUM poses: largest frame-pose time difference, s")->capture_default_str();
  sub.add_option("--max-frames", a->max_frames, "stop after this many frames (0 = all)")->capture_default_str();
  add_frame_selection(sub, a->frames);
  sub.add_option("--threads", a->threads, "worker threads (0 = all cores)")->capture_default_str();
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
