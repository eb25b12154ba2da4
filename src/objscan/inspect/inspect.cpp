#include "objscan/inspect/inspect.h"

#include <chrono>

#include <fmt/format.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/inspect/surface_samples.h"
#include "objscan/io/image_codec.h"
#include "objscan/io/ply.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::inspect {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Opens the scan for consistency: the reconstruction's selection, every k-th of it.
ConsistencyProfile measure_scan(const ScanInput& in, const Trajectory& trajectory, const ProfileOptions& o) {
  std::error_code ec;
  if (!fs::exists(in.path, ec))
    throw_for_file<IoError>(in.path.string(),
                            "the reconstructed scan is not there (give it with --scan, or inspect "
                            "without consistency: --no-consistency)");
  io::SourceOptions so;
  so.compute_intensity = false;
  so.load_ground_truth = false;
  so.camera = in.camera;
  so.depth_scale_per_m = in.depth_scale_per_m;
  so.frames = in.frames;
  std::size_t stride = 1;
  {
    const auto probe = io::open_frame_source(in.path, so);
    stride = profile_stride(probe->frame_count(), o);
  }
  so.frames.stride = in.frames.stride * static_cast<std::int64_t>(stride);
  const auto source = io::open_frame_source(in.path, so);
  return measure_profile(*source, trajectory, stride, o);
}

std::string percent(double share) { return fmt::format("{:.0f}%", 100.0 * share); }

// The camera coverage and the view look through: the report's, else PrimeSense's.
PinholeCamera view_camera(const ReconstructionFolder& f) {
  return report_camera(f).value_or(PinholeCamera::primesense());
}

void write_thumbnail(Inspection& r, const TriangleMesh& mesh, const std::vector<std::uint32_t>& samples,
                     const Trajectory& trajectory, const PinholeCamera& camera, const InspectOptions& o) {
  const auto t0 = Clock::now();
  r.view = choose_view(mesh, samples, trajectory, r.coverage.best_view, camera, o.coverage, o.thumbnail);
  const ImageRgb8 image = render_thumbnail(mesh, *r.view, o.thumbnail);
  io::PngEncodeOptions png;
  png.compression_level = 3;
  io::write_png_rgb(r.folder.dir / kThumbnailFile, image, png);
  r.thumbnail_written = true;
  r.thumbnail_ms = 1e3 * seconds_since(t0);
}

}  // namespace

Verdict judge(const Inspection& r, const InspectOptions& o) {
  const VerdictThresholds& t = o.thresholds;
  std::vector<std::string> fatal;
  const TrackerSignals& s = r.tracker;
  if (s.status == "lost")
    fatal.push_back(s.lost_at ? fmt::format("tracking was lost at frame {}{}", *s.lost_at,
                                            s.lost_reason.empty() ? "" : " (" + s.lost_reason + ")")
                              : "tracking was lost");
  else if (s.status == "failed")
    fatal.push_back("the reconstruction failed");
  if (r.folder.mesh.empty())
    fatal.push_back("there is no mesh (mesh.ply)");
  else if (r.mesh_triangles == 0)
    fatal.push_back("the mesh is empty");
  else if (r.topology.triangles == 0)
    fatal.push_back("the mesh has nothing near the object (the cameras' common focus)");

  std::vector<Check> checks;
  if (r.consistency && r.consistency->consistency.frames_measured > 0) {
    const ConsistencyProfile& p = *r.consistency;
    const double mm = 1e3 * p.within_m;
    checks.push_back(
        at_least("consistency", p.consistency.within, t.min_within,
                 fmt::format("the frames disagree with the model: {} of their depth within {:.0f} mm of "
                             "it (median {:.1f} mm; needs {})",
                             percent(p.consistency.within), mm, 1e3 * p.consistency.median_m, percent(t.min_within))));
    checks.push_back(at_least("worst_window", p.worst.within, t.min_window_within,
                              fmt::format("frames {}-{} disagree with the model: {} of their depth within {:.0f} mm "
                                          "(median {:.1f} mm; needs {})",
                                          p.worst.first_index, p.worst.last_index, percent(p.worst.within), mm,
                                          1e3 * p.worst.median_m, percent(t.min_window_within))));
  }
  if (r.ghosting.samples > 0)
    checks.push_back(at_most("ghosting", r.ghosting.share(), t.max_ghosting,
                             fmt::format("doubled surfaces: {} of the surface has a parallel copy 1.5-6 cm beside it "
                                         "(at most {})",
                                         percent(r.ghosting.share()), percent(t.max_ghosting))));
  if (s.frames_read > 0)
    checks.push_back(
        at_most("rejected_frames", s.rejected_share, t.max_rejected_share,
                fmt::format("the tracker rejected {} of the frames ({} of {}; at most {})", percent(s.rejected_share),
                            s.frames_rejected, s.frames_read, percent(t.max_rejected_share))));
  if (r.topology.triangles > 0 && t.min_largest_component > 0)
    checks.push_back(at_least("largest_component", r.topology.largest_component_share, t.min_largest_component,
                              fmt::format("the mesh is in pieces: the largest holds {} of the area, {} pieces hold "
                                          "1% or more (needs {})",
                                          percent(r.topology.largest_component_share),
                                          r.topology.significant_components, percent(t.min_largest_component))));
  if (r.topology.triangles > 0 && r.region.radius_m > 0 && t.max_extra_pieces >= 0) {
    const double extra = double(std::max<std::size_t>(1, r.topology.significant_components) - 1);
    checks.push_back(at_most("extra_pieces", extra, t.max_extra_pieces,
                             fmt::format("foreign geometry: the object's region holds {} separate pieces of 1% of its "
                                         "area or more (at most {})",
                                         r.topology.significant_components, t.max_extra_pieces + 1)));
  }
  if (r.coverage.samples > 0 && t.min_coverage > 0)
    checks.push_back(
        at_least("coverage", r.coverage.share(), t.min_coverage,
                 fmt::format("only {} of the surface was seen from {} or more directions (needs {})",
                             percent(r.coverage.share()), o.coverage.min_directions, percent(t.min_coverage))));
  return decide(std::move(checks), std::move(fatal));
}

Inspection inspect(const fs::path& dir, const InspectOptions& o, const std::optional<fs::path>& scan) {
  o.check();
  const auto t0 = Clock::now();
  Inspection r;
  r.folder = read_folder(dir);
  r.tracker = read_tracker_signals(r.folder.report, r.folder.frame_log);
  const Trajectory trajectory = r.folder.trajectory.empty() ? Trajectory{} : io::read_trajectory(r.folder.trajectory);
  std::optional<ScanInput> in;
  if (o.measure_consistency && !trajectory.empty()) {
    in = scan_input(r.folder, scan);
    r.scan = in->path.string();
    const auto t1 = Clock::now();
    r.consistency = measure_scan(*in, trajectory, o.consistency);
    r.seconds_consistency = seconds_since(t1);
  }
  TriangleMesh mesh;
  std::vector<std::uint32_t> samples;
  const PinholeCamera camera = view_camera(r.folder);
  if (!r.folder.mesh.empty()) {
    const auto t1 = Clock::now();
    mesh = io::read_ply_mesh(r.folder.mesh);
    r.seconds_read_mesh = seconds_since(t1);
    r.mesh_triangles = mesh.triangles.size();
    if (o.region_factor > 0) {
      r.region = object_region(trajectory, o.region_factor);
      mesh = crop(mesh, r.region);
    }
    r.topology = measure_topology(mesh, o.min_component_share);
    samples = sample_vertices(mesh, o.surface_samples);
    r.ghosting = measure_ghosting(mesh, samples, o.ghosting);
    r.coverage = measure_coverage(mesh, samples, trajectory, camera, o.coverage);
    r.seconds_mesh = seconds_since(t1) - r.seconds_read_mesh;
  }
  r.verdict = judge(r, o);
  if (o.write_thumbnail && r.topology.triangles > 0) write_thumbnail(r, mesh, samples, trajectory, camera, o);
  r.seconds_total = seconds_since(t0);
  write_file_atomic(dir / kInspectionFile, to_json(r, o).dump(2) + "\n");
  return r;
}

json to_json(const Inspection& r, const InspectOptions& o) {
  json j = to_json(r.verdict);
  j["summary"] = summary_line(r);
  j["folder"] = r.folder.dir.string();
  j["scan"] = r.scan.empty() ? json(nullptr) : json(r.scan);
  j["tracker"] = to_json(r.tracker);
  j["consistency"] = r.consistency ? to_json(*r.consistency) : json(nullptr);
  const MeshTopology& t = r.topology;
  j["region"] = {{"centre", {r.region.centre.x(), r.region.centre.y(), r.region.centre.z()}},
                 {"radius_m", r.region.radius_m},
                 {"axes_converge", r.region.converged}};
  j["mesh"] = {
      {"file", r.folder.mesh.empty() ? json(nullptr) : json(r.folder.mesh.filename().string())},
      {"partial", r.folder.partial_mesh},
      {"all_triangles", r.mesh_triangles},
      {"vertices", t.vertices},
      {"triangles", t.triangles},
      {"area_m2", t.area_m2},
      {"components", t.components},
      {"significant_components", t.significant_components},
      {"largest_component_share", t.largest_component_share},
      {"boundary_edges", t.boundary_edges},
      {"boundary_loops", t.boundary_loops},
      {"holes", t.holes},
      {"boundary_length_m", t.boundary_length_m},
      {"hole_perimeter_m", t.hole_perimeter_m},
      {"ghosting", {{"samples", r.ghosting.samples}, {"doubled", r.ghosting.doubled}, {"share", r.ghosting.share()}}},
      {"coverage",
       {{"samples", r.coverage.samples},
        {"views", r.coverage.views},
        {"seen", r.coverage.seen},
        {"covered", r.coverage.covered},
        {"share", r.coverage.share()},
        {"min_directions", o.coverage.min_directions}}}};
  if (r.thumbnail_written) {
    const ThumbnailView& v = *r.view;
    // The camera, for a viewer to start where the thumbnail was taken (image down = camera y).
    const Eigen::Vector3d eye = v.world_from_camera.translation(), down = v.world_from_camera.linear().col(1);
    j["thumbnail"] = {{"file", kThumbnailFile},
                      {"size_px", o.thumbnail.size_px},
                      {"ms", r.thumbnail_ms},
                      {"from_pose", v.from_pose},
                      {"target", {v.target.x(), v.target.y(), v.target.z()}},
                      {"eye", {eye.x(), eye.y(), eye.z()}},
                      {"down", {down.x(), down.y(), down.z()}},
                      {"radius_m", v.radius_m}};
  } else {
    j["thumbnail"] = nullptr;
  }
  j["seconds"] = {{"consistency", r.seconds_consistency},
                  {"read_mesh", r.seconds_read_mesh},
                  {"mesh", r.seconds_mesh},
                  {"thumbnail", 1e-3 * r.thumbnail_ms},
                  {"total", r.seconds_total}};
  const VerdictThresholds& th = o.thresholds;
  j["thresholds"] = {{"min_within", th.min_within},
                     {"min_window_within", th.min_window_within},
                     {"max_ghosting", th.max_ghosting},
                     {"max_rejected_share", th.max_rejected_share},
                     {"min_largest_component", th.min_largest_component},
                     {"max_extra_pieces", th.max_extra_pieces},
                     {"min_coverage", th.min_coverage}};
  j["version"] = o.version;
  return j;
}

std::string summary_line(const Inspection& r) {
  std::string line = fmt::format("{} (score {:.2f})", r.verdict.accept ? "accept" : "reject", r.verdict.score);
  if (!r.verdict.accept) return line + ": " + fmt::format("{}", fmt::join(r.verdict.reasons, "; "));
  std::vector<std::string> parts;
  if (r.consistency) {
    const ConsistencyProfile& p = *r.consistency;
    parts.push_back(fmt::format("{} of the depth within {:.0f} mm of the model (worst frames {}-{}: {})",
                                percent(p.consistency.within), 1e3 * p.within_m, p.worst.first_index,
                                p.worst.last_index, percent(p.worst.within)));
  }
  parts.push_back(fmt::format("ghosting {:.1f}%", 100.0 * r.ghosting.share()));
  parts.push_back(
      fmt::format("{} piece{}", r.topology.significant_components, r.topology.significant_components == 1 ? "" : "s"));
  parts.push_back(fmt::format("coverage {}", percent(r.coverage.share())));
  parts.push_back(fmt::format("{} frames rejected", r.tracker.frames_rejected));
  return line + ": " + fmt::format("{}", fmt::join(parts, ", "));
}

}  // namespace objscan::inspect
