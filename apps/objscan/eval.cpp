// objscan eval traj | mesh: trajectory error (ATE/RPE, TUM conventions) and
// mesh accuracy/completeness/F-score, through the eval library's API.
#include <memory>
#include <vector>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/error.h"
#include "objscan/eval/consistency.h"
#include "objscan/eval/ground_truth.h"
#include "objscan/io/frame_source.h"
#include "objscan/eval/reference_surface.h"
#include "objscan/eval/report.h"
#include "objscan/eval/svg_plot.h"
#include "objscan/eval/trajectory_eval.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

struct TrajArgs {
  std::string gt, est, align = "se3", delta_unit = "seconds", associate = "auto", plot;
  double delta = 1.0, max_difference_s = 0.02, offset_s = 0.0;
  bool json = false;
};

struct ConsistencyArgs {
  std::string scan, traj, intrinsics;
  eval::ConsistencyOptions options;
  FrameSelectionArgs frames;
  bool json = false;
};

struct MeshArgs {
  std::string ref, est;
  eval::MeshEvalOptions options;
  double crop_radius_m = 0.0;
  std::vector<double> crop_center;
  bool no_crop = false;
  bool json = false;
};

eval::Association parse_association(const std::string& s) {
  if (s == "auto") return eval::Association::kAuto;
  if (s == "timestamp") return eval::Association::kTimestamp;
  if (s == "index") return eval::Association::kIndex;
  throw InvalidArgument(fmt::format("--associate must be auto, timestamp or index (got \"{}\")", s));
}

void run_traj(const TrajArgs& a) {
  eval::TrajectoryEvalOptions o;
  o.alignment = eval::parse_alignment(a.align);
  o.association = {parse_association(a.associate), a.max_difference_s, a.offset_s};
  o.rpe = {a.delta, eval::parse_delta_unit(a.delta_unit)};
  o.check();
  const Trajectory gt = eval::read_trajectory_or_scan(a.gt);
  const Trajectory est = eval::read_trajectory_or_scan(a.est);
  eval::TrajectoryEvaluation e;
  try {
    e = eval::evaluate_trajectory(gt, est, o);
  } catch (const InvalidArgument& err) {
    throw InvalidArgument(fmt::format("{} vs {}: {}", a.gt, a.est, err.what()));
  }
  if (!a.plot.empty()) eval::write_trajectory_plot(a.plot, gt, est, e);
  if (a.json) {
    nlohmann::json j = eval::to_json(e);
    j["gt"] = a.gt;
    j["est"] = a.est;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}{}", eval::format_report(e), a.plot.empty() ? "" : fmt::format("plot: {}\n", a.plot));
  }
}

void run_mesh(const MeshArgs& a) {
  eval::MeshEvalOptions o = a.options;
  o.crop_radius_m = a.crop_radius_m;
  if (!a.crop_center.empty()) {
    require(a.crop_center.size() == 3, "--crop-center takes x,y,z");
    o.crop_center = Eigen::Vector3d(a.crop_center[0], a.crop_center[1], a.crop_center[2]);
  }
  if (!a.no_crop) eval::apply_reference_crop(a.ref, o);
  o.check();
  const auto ref = eval::load_evaluation_points(a.ref, o);
  const auto est = eval::load_evaluation_points(a.est, o);
  const eval::MeshEvaluation e = eval::evaluate_points(est, ref, o);
  if (a.json) {
    nlohmann::json j = eval::to_json(e);
    j["ref"] = a.ref;
    j["est"] = a.est;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{}", eval::format_report(e));
  }
}

void run_consistency(const ConsistencyArgs& a) {
  a.options.check();
  io::SourceOptions so;
  so.compute_intensity = false;
  so.load_ground_truth = false;
  so.frames = a.frames.selection();
  if (!a.intrinsics.empty()) so.intrinsics_file = a.intrinsics;
  const Trajectory poses = eval::read_trajectory_or_scan(a.traj.empty() ? a.scan : a.traj);
  const auto src = io::open_frame_source(a.scan, so);
  const eval::Consistency c = eval::measure_consistency(*src, poses, a.options);
  if (a.json) {
    nlohmann::json frames = nlohmann::json::array();
    for (const eval::FrameConsistency& f : c.frames) frames.push_back({{"index", f.index}, {"median_m", f.median_m}});
    nlohmann::json j = {{"scan", a.scan}, {"trajectory", a.traj.empty() ? a.scan : a.traj},
                        {"median_m", c.median_m}, {"p90_m", c.p90_m}, {"within", c.within},
                        {"within_m", a.options.within_m}, {"frames_fused", c.frames_fused},
                        {"frames_measured", c.frames_measured}, {"points", c.points}, {"frames", frames}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("frames fused {}, measured {} (every {}th), {} points\n", c.frames_fused, c.frames_measured,
             a.options.every, c.points);
  fmt::print("depth to the fused surface: median {:.2f} mm, p90 {:.2f} mm, {:.1f}% within {:.1f} mm\n",
             1e3 * c.median_m, 1e3 * c.p90_m, 100.0 * c.within, 1e3 * a.options.within_m);
}

void add_consistency(CLI::App& sub) {
  auto a = std::make_shared<ConsistencyArgs>();
  sub.add_option("scan", a->scan, "the scan")->required();
  sub.add_option("--traj", a->traj, "its trajectory (TUM or .log, by frame number); default: the scan's own poses");
  sub.add_option("--intrinsics", a->intrinsics, "intrinsics file (Open3D JSON or 3x3 K), overriding the scan's");
  sub.add_option("--every", a->options.every, "measure every k-th frame that has a pose")->capture_default_str();
  sub.add_option("--voxel", a->options.tsdf.voxel_size_m, "fusion voxel, metres")->capture_default_str();
  sub.add_option("--trunc", a->options.tsdf.sdf_trunc_m, "fusion truncation, metres")->capture_default_str();
  sub.add_option("--depth-max", a->options.tsdf.depth_max_m, "ignore depth beyond this, metres")->capture_default_str();
  sub.add_flag("--to-mesh", a->options.to_mesh_vertices,
               "distance to the nearest vertex of the fused mesh (else the TSDF's own distance)");
  sub.add_flag("--json", a->json, "print JSON (with the per-frame medians) instead of text");
  add_frame_selection(sub, a->frames);
  sub.callback([a] { run_consistency(*a); });
}

void add_traj(CLI::App& sub) {
  auto a = std::make_shared<TrajArgs>();
  sub.add_option("--gt", a->gt, "ground truth: TUM or .log file, or a scan (TUM folder, 7-Scenes folder, ...)")
      ->required();
  sub.add_option("--est", a->est, "estimated trajectory: TUM or .log file")->required();
  sub.add_option("--align", a->align, "alignment before ATE: se3 (TUM), sim3 (monocular), none")
      ->capture_default_str();
  sub.add_option("--delta", a->delta, "RPE interval (TUM default: 1 s)")->capture_default_str();
  sub.add_option("--delta-unit", a->delta_unit, "RPE interval unit: frames, seconds, metres")->capture_default_str();
  sub.add_option("--associate", a->associate, "pairing: auto, timestamp (TUM rule), index")->capture_default_str();
  sub.add_option("--max-difference", a->max_difference_s, "largest stamp difference of a pair, s (TUM: 0.02)")
      ->capture_default_str();
  sub.add_option("--offset", a->offset_s, "time offset added to the estimate's stamps, s")->capture_default_str();
  sub.add_flag("--json", a->json, "print JSON instead of text");
  sub.add_option("--plot", a->plot, "write an SVG plot (top view and error over time) here");
  sub.callback([a] { run_traj(*a); });
}

void add_mesh(CLI::App& sub) {
  auto a = std::make_shared<MeshArgs>();
  sub.add_option("--ref", a->ref, "reference: PLY mesh or cloud, or synth:<scene> (its analytic surface)")
      ->required();
  sub.add_option("--est", a->est, "estimate: PLY mesh or point cloud")->required();
  sub.add_option("--threshold", a->options.threshold_m, "F-score distance threshold, metres")->capture_default_str();
  sub.add_option("--samples", a->options.samples, "points sampled per mesh, uniform by area")->capture_default_str();
  sub.add_option("--seed", a->options.seed, "sampling seed")->capture_default_str();
  sub.add_option("--crop-radius", a->crop_radius_m,
                 "accuracy/precision only for estimate points within this distance of --crop-center, metres "
                 "(synth:<scene> references: their own region by default)");
  sub.add_option("--crop-center", a->crop_center, "centre of the crop sphere, x,y,z metres (default 0,0,0)")
      ->delimiter(',')
      ->expected(3);
  sub.add_flag("--no-crop", a->no_crop, "evaluate every estimate point, even beyond a synth reference's region");
  sub.add_flag("--json", a->json, "print JSON instead of text");
  sub.callback([a] { run_mesh(*a); });
}

}  // namespace

void add_eval(CLI::App& sub) {
  sub.require_subcommand(1);
  add_traj(*sub.add_subcommand("traj", "trajectory error: ATE and RPE against ground truth (TUM conventions)"));
  add_mesh(*sub.add_subcommand("mesh", "mesh accuracy, completeness and F-score against a reference"));
  add_consistency(*sub.add_subcommand(
      "consistency", "self-consistency without ground truth: the frames fused at their poses, every k-th frame's "
                     "depth against that surface"));
}

}  // namespace objscan::cli
