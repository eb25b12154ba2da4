// Stage 5: every tracked frame fused at its final pose into one TSDF (Open3D
// integrate_scene.py), the mesh extracted; the trajectories written.
#include <chrono>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/hifi/digest.h"
#include "objscan/hifi/stages.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"
#include "objscan/pipeline/reconstruct.h"
#include "objscan/tracking/preprocess.h"
#include "objscan/tsdf/volume.h"

namespace objscan::hifi::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json tsdf_json(const tsdf::TsdfOptions& t) {
  return {{"voxel_size_m", t.voxel_size_m}, {"sdf_trunc_m", t.sdf_trunc_m},     {"depth_min_m", t.depth_min_m},
          {"depth_max_m", t.depth_max_m},   {"point_to_plane", t.point_to_plane}, {"max_weight", t.max_weight},
          {"weight_dropoff", t.weight_dropoff}, {"contour_free_space_weight", t.contour_free_space_weight}};
}

// The earlier run's mesh counts if its manifest matches `d` and the mesh exists.
std::optional<json> reusable(const fs::path& outdir, const std::string& d, const char* mesh_name) {
  std::error_code ec;
  const fs::path manifest = outdir / "integration.manifest.json";
  if (!fs::exists(manifest, ec) || (mesh_name && !fs::exists(outdir / mesh_name, ec))) return std::nullopt;
  try {
    const json j = json::parse(read_file(manifest));
    if (j.at("digest") != d) return std::nullopt;
    return j.at("report");
  } catch (const Error&) {
    return std::nullopt;
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

// Reads the scan again and fuses the posed frames (in ordinal order).
tsdf::TsdfVolume integrate(io::FrameSource& source, const HifiOptions& o, const std::vector<PosedFrame>& posed,
                           const StageCallback& cb) {
  tsdf::TsdfVolume volume(o.tracker.tsdf);
  tracking::ColorRegistrar registrar(o.tracker.preprocess.color_registration, o.tracker.tsdf.depth_min_m,
                                     o.tracker.tsdf.depth_max_m);
  source.reset();
  RgbdFrame frame;
  std::size_t p = 0;
  for (std::size_t ordinal = 0; p < posed.size(); ++ordinal) {
    const io::FrameStatus st = source.next(frame);
    if (st == io::FrameStatus::kEnd)
      throw_for_file(source.path().string(), "the scan ended at frame {} on reading it again", ordinal);
    if (ordinal != posed[p].ordinal) continue;
    if (st != io::FrameStatus::kOk || frame.index != posed[p].pose.index)
      throw_for_file(source.path().string(),
                     "frame {} changed between the fragment and integration stages (read: {}, index {})",
                     posed[p].pose.index, io::to_string(st), frame.index);
    registrar.apply(source.camera(), frame);  // colour registered to depth, as the tracker fuses it
    volume.integrate(frame, source.camera(), posed[p].pose.world_from_camera);
    ++p;
    if (cb) cb("integration", p, posed.size());
  }
  return volume;
}

}  // namespace

const char* mesh_file_name(const HifiOptions& o, const HifiResult& r) {
  if (!o.write_mesh) return nullptr;
  return mesh_file_name(r.status);
}

void run_integration(io::FrameSource& source, const HifiOptions& o, const fs::path& outdir,
                     const std::string& scene_digest, const StageCallback& cb, HifiResult& r) {
  const std::vector<PosedFrame> posed = posed_frames(r.fragments, r.world_from_fragment, r.placed);
  r.trajectory.clear();
  for (const PosedFrame& f : posed) r.trajectory.push_back(f.pose);
  io::write_tum_trajectory(outdir / "trajectory.txt", r.trajectory);
  io::write_log_trajectory(outdir / "trajectory.log", r.trajectory);
  const char* mesh_name = mesh_file_name(o, r);
  // Not whole: no mesh.ply (as the fast pipeline), the placed part in
  // mesh.partial.ply; an earlier run's mesh of the other kind is removed.
  std::error_code ec;
  fs::remove(outdir / pipeline::mesh_file_name(r.status == HifiStatus::kLost), ec);
  const json placed = r.placed;
  const std::string d = digest(scene_digest + tsdf_json(o.tracker.tsdf).dump() + (mesh_name ? mesh_name : "none") +
                               placed.dump());
  if (o.resume) {
    if (const std::optional<json> done = reusable(outdir, d, mesh_name)) {
      r.reused.integration = true;
      r.mesh_vertices = done->at("vertices").get<std::size_t>();
      r.mesh_triangles = done->at("triangles").get<std::size_t>();
      return;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const tsdf::TsdfVolume volume = integrate(source, o, posed, cb);
  if (mesh_name) {
    const TriangleMesh mesh = volume.extract_mesh();
    io::write_ply(outdir / mesh_name, mesh);
    r.mesh_vertices = mesh.vertices.size();
    r.mesh_triangles = mesh.triangles.size();
  }
  r.seconds.integration = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json report = {{"vertices", r.mesh_vertices}, {"triangles", r.mesh_triangles}, {"blocks", volume.num_blocks()}};
  write_file_atomic(outdir / "integration.manifest.json",
                    json{{"digest", d}, {"seconds", r.seconds.integration}, {"report", report}}.dump(1) + "\n");
}

}  // namespace objscan::hifi::detail
