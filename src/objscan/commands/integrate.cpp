#include "objscan/commands/integrate.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "objscan/commands/reconstruct.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/pipeline/report.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tsdf/preview.h"
#include "objscan/tsdf/volume.h"

namespace objscan::commands {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Poses by frame: by index, or by nearest timestamp.
class PoseLookup {
 public:
  PoseLookup(Trajectory traj, bool by_time, double max_dt_s)
      : traj_(std::move(traj)), by_time_(by_time), max_dt_s_(max_dt_s) {
    if (by_time_)
      std::sort(traj_.begin(), traj_.end(),
                [](const StampedPose& a, const StampedPose& b) { return a.timestamp_s < b.timestamp_s; });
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
    if (it != traj_.begin() &&
        (best == nullptr || f.timestamp_s - std::prev(it)->timestamp_s < best->timestamp_s - f.timestamp_s))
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
  return {{"voxel_size_m", o.voxel_size_m},
          {"sdf_trunc_m", o.sdf_trunc_m},
          {"depth_min_m", o.depth_min_m},
          {"depth_max_m", o.depth_max_m},
          {"max_weight", o.max_weight},
          {"point_to_plane", o.point_to_plane},
          {"contour_free_space_weight", o.contour_free_space_weight},
          {"weight_dropoff", o.weight_dropoff},
          {"allocation_stride_px", o.allocation_stride_px},
          {"max_blocks", o.max_blocks}};
}

std::optional<PoseLookup> pose_lookup(const IntegrateSettings& s, const io::FrameSource& src) {
  if (s.poses.empty()) {
    require(src.has_ground_truth(), "{} ({}) carries no poses: give poses (a trajectory.txt or .log)",
            src.path().string(), src.format_name());
    return std::nullopt;
  }
  const bool tum = io::detect_trajectory_format(s.poses) == io::TrajectoryFormat::kTum;
  return PoseLookup(io::read_trajectory(s.poses), tum && src.has_timestamps(), s.max_dt);
}

// Reads and fuses every frame with a pose.
Totals fuse_all(const IntegrateSettings& s, io::FrameSource& src, const std::optional<PoseLookup>& lookup,
                tracking::ColorRegistrar& registrar, tsdf::TsdfVolume& volume, const IntegrateProgress& on_frame) {
  Totals t;
  RgbdFrame frame;
  for (std::size_t seen = 0; s.max_frames == 0 || seen < s.max_frames; ++seen) {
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
    const tsdf::IntegrateStats st = volume.integrate(frame, src.camera(), *pose);
    t.allocate_ms += st.allocate_ms;
    t.prepare_ms += st.prepare_ms;
    t.fuse_ms += st.integrate_ms;
    t.blocks_touched += st.blocks_touched;
    t.poses.push_back(*pose);
    ++t.frames;
    if (on_frame) on_frame(seen + 1, volume.num_blocks());
  }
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

void prepare_output(const fs::path& output) {
  require(output.extension() == ".ply", "output {}: the mesh must be a .ply file", output.string());
  if (const fs::path dir = output.parent_path(); !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    require(!ec, "output {}: cannot create the folder {}: {}", output.string(), dir.string(), ec.message());
  }
}

}  // namespace

std::span<const Option<IntegrateSettings>> IntegrateSettings::options() {
  using S = IntegrateSettings;
  static const std::array<Option<S>, 11> kOptions{{
      {"poses", "world_from_camera trajectory (TUM or .log); default: the scan's own poses", &S::poses},
      {"preview", "write raycast views (colour | shaded normals) as PNG into this folder", &S::preview},
      {"voxel", "voxel size, metres", &S::voxel},
      {"trunc", "truncation distance, metres", &S::trunc},
      {"depth_max", "ignore depth beyond this, metres", &S::depth_max},
      {"depth_min", "ignore depth below this, metres", &S::depth_min},
      {"projective", "fuse the projective distance d - z (as Open3D) instead of the point-to-plane distance",
       &S::projective},
      {"color_camera", kColorCameraHelp, &S::color_camera},
      {"max_dt", "TUM poses: largest frame-pose time difference, s", &S::max_dt, kPositive},
      {"max_frames", "stop after this many frames (0 = all)", &S::max_frames},
      {"threads", "worker threads (0 = all cores)", &S::threads},
  }};
  return kOptions;
}

tsdf::TsdfOptions IntegrateSettings::tsdf_options() const {
  check_values(*this, options());
  tsdf::TsdfOptions o;
  o.voxel_size_m = voxel;
  o.sdf_trunc_m = trunc;
  o.depth_max_m = depth_max;
  o.depth_min_m = depth_min;
  o.point_to_plane = !projective;
  return o;
}

void IntegrateSettings::check() const { tsdf_options().check(); }

IntegrateResult integrate(io::FrameSource& source, const IntegrateSettings& s, const fs::path& output,
                          const IntegrateProgress& on_frame) {
  s.check();
  if (!output.empty()) prepare_output(output);
  const ThreadLimit limit(s.threads);
  const std::optional<PoseLookup> lookup = pose_lookup(s, source);
  const tsdf::TsdfOptions to = s.tsdf_options();
  const tracking::ColorRegistration registration = pipeline::color_registration_for(s.color_camera, source);
  tracking::ColorRegistrar registrar(registration, to.depth_min_m, to.depth_max_m);
  tsdf::TsdfVolume volume(to);
  const auto t_start = Clock::now();
  const Totals t = fuse_all(s, source, lookup, registrar, volume, on_frame);
  require(t.frames > 0, "{}: no frame could be integrated ({} without a pose, {} unreadable)", source.path().string(),
          t.skipped_no_pose, t.bad_frames);
  IntegrateResult r;
  auto t0 = Clock::now();
  r.mesh = volume.extract_mesh();
  const double mesh_ms = ms_since(t0);
  t0 = Clock::now();
  if (!output.empty()) io::write_ply(output, r.mesh);
  const double write_ms = ms_since(t0);
  if (!s.preview.empty()) write_previews(s.preview, volume, source.camera(), t.poses);
  r.frames = t.frames;
  r.skipped_no_pose = t.skipped_no_pose;
  r.unreadable = t.bad_frames;
  r.blocks = volume.num_blocks();
  r.memory_mb = static_cast<double>(volume.memory_bytes()) / 1e6;
  const double n = static_cast<double>(t.frames);
  r.report = {
      {"scan", source.path().string()},
      {"format", source.format_name()},
      {"poses", s.poses.empty() ? "scan ground truth" : s.poses},
      {"pose_matching", lookup ? std::string(lookup->rule()) : "per frame"},
      {"options", options_json(to)},
      {"color_registration", pipeline::color_registration_json(registration)},
      {"camera", source.camera().to_string()},
      {"selection", pipeline::frame_selection_json(source.selection())},
      {"frames", {{"integrated", t.frames}, {"skipped_no_pose", t.skipped_no_pose}, {"unreadable", t.bad_frames}}},
      {"blocks", r.blocks},
      {"memory_mb", r.memory_mb},
      {"ms_per_frame",
       {{"read", t.read_ms / n},
        {"allocate", t.allocate_ms / n},
        {"prepare", t.prepare_ms / n},
        {"fuse", t.fuse_ms / n}}},
      {"blocks_touched_per_frame", static_cast<double>(t.blocks_touched) / n},
      {"mesh",
       {{"vertices", r.mesh.vertices.size()},
        {"triangles", r.mesh.triangles.size()},
        {"extract_ms", mesh_ms},
        {"write_ms", write_ms}}},
      {"total_s", ms_since(t_start) / 1000.0}};
  if (!output.empty()) {
    fs::path report_path = output;
    report_path.replace_extension(".report.json");
    write_file_atomic(report_path, r.report.dump(2) + "\n");
  }
  return r;
}

}  // namespace objscan::commands
