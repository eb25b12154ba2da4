#include "objscan/commands/evaluate.h"

#include <array>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/eval/ground_truth.h"
#include "objscan/eval/reference_surface.h"
#include "objscan/eval/report.h"
#include "objscan/eval/svg_plot.h"

namespace objscan::commands {

eval::Association parse_association(const std::string& s) {
  if (s == "auto") return eval::Association::kAuto;
  if (s == "timestamp") return eval::Association::kTimestamp;
  if (s == "index") return eval::Association::kIndex;
  throw InvalidArgument(fmt::format("associate must be auto, timestamp or index (got \"{}\")", s));
}

std::span<const Option<TrajEvalSettings>> TrajEvalSettings::options() {
  using S = TrajEvalSettings;
  static const std::array<Option<S>, 7> kOptions{{
      {"align", "alignment before ATE: se3 (TUM), sim3 (monocular), none", &S::align},
      {"delta", "RPE interval (TUM default: 1 s)", &S::delta},
      {"delta_unit", "RPE interval unit: frames, seconds, metres", &S::delta_unit},
      {"associate", "pairing: auto, timestamp (TUM rule), index", &S::associate},
      {"max_difference", "largest stamp difference of a pair, s (TUM: 0.02)", &S::max_difference},
      {"offset", "time offset added to the estimate's stamps, s", &S::offset},
      {"plot", "write an SVG plot (top view and error over time) here", &S::plot},
  }};
  return kOptions;
}

eval::TrajectoryEvalOptions TrajEvalSettings::eval_options() const {
  check_values(*this, options());
  eval::TrajectoryEvalOptions o;
  o.alignment = eval::parse_alignment(align);
  o.association = {parse_association(associate), max_difference, offset};
  o.rpe = {delta, eval::parse_delta_unit(delta_unit)};
  o.check();
  return o;
}

TrajEvalResult evaluate_trajectories(Trajectory gt, Trajectory est, const std::string& gt_name,
                                     const std::string& est_name, const TrajEvalSettings& s) {
  const eval::TrajectoryEvalOptions o = s.eval_options();
  TrajEvalResult r;
  r.gt = std::move(gt);
  r.est = std::move(est);
  try {
    r.evaluation = eval::evaluate_trajectory(r.gt, r.est, o);
  } catch (const InvalidArgument& err) {
    throw InvalidArgument(fmt::format("{} vs {}: {}", gt_name, est_name, err.what()));
  }
  if (!s.plot.empty()) eval::write_trajectory_plot(s.plot, r.gt, r.est, r.evaluation);
  r.report = eval::to_json(r.evaluation);
  r.report["gt"] = gt_name;
  r.report["est"] = est_name;
  return r;
}

TrajEvalResult evaluate_trajectory_files(const std::string& gt, const std::string& est, const TrajEvalSettings& s) {
  s.eval_options();  // bad options before any file is read
  return evaluate_trajectories(eval::read_trajectory_or_scan(gt), eval::read_trajectory_or_scan(est), gt, est, s);
}

std::span<const Option<MeshEvalSettings>> MeshEvalSettings::options() {
  using S = MeshEvalSettings;
  static const std::array<Option<S>, 6> kOptions{{
      {"threshold", "F-score distance threshold, metres", &S::threshold},
      {"samples", "points sampled per mesh, uniform by area", &S::samples},
      {"seed", "sampling seed", &S::seed},
      {"crop_radius",
       "accuracy/precision only for estimate points within this distance of crop_center, metres (synth:<scene> "
       "references: their own region by default)",
       &S::crop_radius},
      {"crop_center", "centre of the crop sphere, x,y,z metres (default 0,0,0)", &S::crop_center, {}, 3},
      {"no_crop", "evaluate every estimate point, even beyond a synth reference's region", &S::no_crop},
  }};
  return kOptions;
}

MeshEvalResult evaluate_mesh_files(const std::string& ref, const std::string& est, const MeshEvalSettings& s) {
  check_values(s, MeshEvalSettings::options());
  eval::MeshEvalOptions o;
  o.threshold_m = s.threshold;
  o.samples = s.samples;
  o.seed = s.seed;
  o.crop_radius_m = s.crop_radius;
  if (!s.crop_center.empty()) o.crop_center = Eigen::Vector3d(s.crop_center[0], s.crop_center[1], s.crop_center[2]);
  if (!s.no_crop) eval::apply_reference_crop(ref, o);
  o.check();
  const auto ref_points = eval::load_evaluation_points(ref, o);
  const auto est_points = eval::load_evaluation_points(est, o);
  MeshEvalResult r;
  r.evaluation = eval::evaluate_points(est_points, ref_points, o);
  r.report = eval::to_json(r.evaluation);
  r.report["ref"] = ref;
  r.report["est"] = est;
  return r;
}

}  // namespace objscan::commands
