#include "objscan/eval/report.h"

#include <fmt/format.h>

namespace objscan::eval {

namespace {

std::string_view to_string(Association a) {
  switch (a) {
    case Association::kAuto: return "auto";
    case Association::kTimestamp: return "timestamp";
    case Association::kIndex: return "index";
  }
  return "auto";
}

nlohmann::json to_json(const Sim3& s) {
  nlohmann::json rot = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rot.push_back({s.rotation(r, 0), s.rotation(r, 1), s.rotation(r, 2)});
  return {{"scale", s.scale},
          {"rotation", rot},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

// "rmse 0.0123  mean ...  (n = 42)" with values multiplied by `factor`.
std::string stats_line(const ErrorStats& s, double factor, std::string_view unit) {
  return fmt::format("rmse {:.4f} {u}  mean {:.4f} {u}  median {:.4f} {u}  std {:.4f} {u}  min {:.4f} {u}  "
                     "max {:.4f} {u}  (n = {})",
                     s.rmse * factor, s.mean * factor, s.median * factor, s.std * factor, s.min * factor,
                     s.max * factor, s.count, fmt::arg("u", unit));
}

}  // namespace

nlohmann::json to_json(const ErrorStats& s) {
  return {{"count", s.count}, {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median},
          {"std", s.std},     {"min", s.min},   {"max", s.max}};
}

nlohmann::json to_json(const TrajectoryEvaluation& e) {
  const TrajectoryEvalOptions& o = e.options;
  return {{"gt_poses", e.gt_poses},
          {"est_poses", e.est_poses},
          {"matched", e.pairs.size()},
          {"matched_frames",
           {{"gt", {e.matched_frames.gt_first, e.matched_frames.gt_last}},
            {"est", {e.matched_frames.est_first, e.matched_frames.est_last}},
            {"same_index", e.matched_frames.same_index}}},
          {"association",
           {{"method", to_string(e.association_used)},
            {"max_difference_s", o.association.max_difference_s},
            {"offset_s", o.association.offset_s}}},
          {"alignment", to_string(o.alignment)},
          {"gt_from_est", to_json(e.gt_from_est)},
          {"ate_m", to_json(e.ate_m)},
          {"rpe",
           {{"delta", o.rpe.delta},
            {"delta_unit", to_string(o.rpe.unit)},
            {"pairs", e.rpe.pairs},
            {"translation_m", to_json(e.rpe.translation_m)},
            {"rotation_deg", to_json(e.rpe.rotation_deg)}}}};
}

nlohmann::json to_json(const MeshEvaluation& e) {
  return {{"est_points", e.est_points},   {"est_cropped", e.est_cropped}, {"ref_points", e.ref_points},
          {"crop_radius_m", e.options.crop_radius_m},
          {"crop_center", {e.options.crop_center.x(), e.options.crop_center.y(), e.options.crop_center.z()}},
          {"samples", e.options.samples}, {"seed", e.options.seed},
          {"threshold_m", e.options.threshold_m},
          {"accuracy_m", to_json(e.accuracy_m)},
          {"completeness_m", to_json(e.completeness_m)},
          {"precision", e.precision},     {"recall", e.recall},
          {"fscore", e.fscore}};
}

std::string format_report(const TrajectoryEvaluation& e) {
  const TrajectoryEvalOptions& o = e.options;
  std::string s = fmt::format("poses: {} ground truth, {} estimate, {} matched ({})\n", e.gt_poses, e.est_poses,
                              e.pairs.size(), to_string(e.association_used));
  // Files of other tools number their poses by position, not by frame: the
  // line would only alarm there.
  const MatchedFrames& f = e.matched_frames;
  if (f.same_index > 0 || e.association_used == Association::kIndex)
    s += fmt::format("matched frames: ground truth {}..{}, estimate {}..{}; {} pairs of the same frame number\n",
                     f.gt_first, f.gt_last, f.est_first, f.est_last, f.same_index);
  s += fmt::format("alignment: {} (scale {:.6f})\n", to_string(o.alignment), e.gt_from_est.scale);
  s += "ATE translation: " + stats_line(e.ate_m, 100.0, "cm") + "\n";
  s += fmt::format("RPE over {} {}: {} pairs\n", o.rpe.delta, to_string(o.rpe.unit), e.rpe.pairs);
  if (e.rpe.pairs > 0) {
    s += "  translation: " + stats_line(e.rpe.translation_m, 100.0, "cm") + "\n";
    s += "  rotation:    " + stats_line(e.rpe.rotation_deg, 1.0, "deg") + "\n";
  }
  return s;
}

std::string format_report(const MeshEvaluation& e) {
  std::string s = fmt::format("points: {} estimate, {} reference\n", e.est_points, e.ref_points);
  if (e.options.crop_radius_m > 0) {
    s += fmt::format("crop: within {:.3f} m of ({:.3f}, {:.3f}, {:.3f}); {} estimate points outside count for "
                     "completeness only\n",
                     e.options.crop_radius_m, e.options.crop_center.x(), e.options.crop_center.y(),
                     e.options.crop_center.z(), e.est_cropped);
  }
  s += "accuracy (estimate -> reference):     " + stats_line(e.accuracy_m, 1000.0, "mm") + "\n";
  s += "completeness (reference -> estimate): " + stats_line(e.completeness_m, 1000.0, "mm") + "\n";
  s += fmt::format("at {:.1f} mm: precision {:.4f}  recall {:.4f}  F-score {:.4f}\n", e.options.threshold_m * 1000.0,
                   e.precision, e.recall, e.fscore);
  return s;
}

}  // namespace objscan::eval
