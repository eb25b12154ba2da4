// objscan eval traj | mesh: trajectory error (ATE/RPE, TUM conventions) and
// mesh accuracy/completeness/F-score, through the eval library's API.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/commands/evaluate.h"
#include "objscan/core/error.h"
#include "objscan/eval/consistency.h"
#include "objscan/eval/ground_truth.h"
#include "objscan/eval/reference_surface.h"
#include "objscan/eval/report.h"
#include "objscan/eval/svg_plot.h"
#include "objscan/eval/trajectory_eval.h"
#include "objscan/io/frame_source.h"
#include "option_table_cli.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

struct TrajArgs {
  std::string gt, est;
  commands::TrajEvalSettings settings;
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
  commands::MeshEvalSettings settings;
  bool json = false;
};

void run_traj(const TrajArgs& a) {
  const commands::TrajEvalResult r = commands::evaluate_trajectory_files(a.gt, a.est, a.settings);
  if (a.json)
    fmt::print("{}\n", r.report.dump(2));
  else
    fmt::print("{}{}", eval::format_report(r.evaluation),
               a.settings.plot.empty() ? "" : fmt::format("plot: {}\n", a.settings.plot));
}

void run_mesh(const MeshArgs& a) {
  const commands::MeshEvalResult r = commands::evaluate_mesh_files(a.ref, a.est, a.settings);
  if (a.json)
    fmt::print("{}\n", r.report.dump(2));
  else
    fmt::print("{}", eval::format_report(r.evaluation));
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
  sub.add_option("--gt", a->gt, "ground truth: TUM or .log file, or a scan (TUM folder, 7-Scenes folder, .sens, ...)")
      ->required();
  sub.add_option("--est", a->est, "estimated trajectory: TUM or .log file")->required();
  add_table_options(sub, a->settings, commands::TrajEvalSettings::options());
  sub.add_flag("--json", a->json, "print JSON instead of text");
  sub.callback([a] { run_traj(*a); });
}

void add_mesh(CLI::App& sub) {
  auto a = std::make_shared<MeshArgs>();
  sub.add_option("--ref", a->ref, "reference: PLY mesh or cloud, or synth:<scene> (its analytic surface)")
      ->required();
  sub.add_option("--est", a->est, "estimate: PLY mesh or point cloud")->required();
  add_table_options(sub, a->settings, commands::MeshEvalSettings::options());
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
