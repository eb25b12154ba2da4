// `objscan eval traj` and `objscan eval mesh` (and the Python module's
// eval_traj() and eval_mesh()): their options as tables, defaults from the
// eval library's options, and the evaluations with their JSON reports.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/commands/option_table.h"
#include "objscan/eval/mesh_eval.h"
#include "objscan/eval/trajectory_eval.h"

namespace objscan::commands {

struct TrajEvalSettings {
  std::string align = "se3";
  double delta = eval::RpeOptions{}.delta;
  std::string delta_unit = "seconds";
  std::string associate = "auto";
  double max_difference = eval::AssociationOptions{}.max_difference_s;
  double offset = eval::AssociationOptions{}.offset_s;
  std::string plot;  // an SVG plot to write, or empty

  static std::span<const Option<TrajEvalSettings>> options();
  eval::TrajectoryEvalOptions eval_options() const;  // checked; InvalidArgument naming the option
};

struct TrajEvalResult {
  Trajectory gt, est;
  eval::TrajectoryEvaluation evaluation;
  nlohmann::json report;  // `objscan eval traj --json`
};

// ATE and RPE of `est` against `gt`, named so in the report and in errors;
// writes the plot if asked.
TrajEvalResult evaluate_trajectories(Trajectory gt, Trajectory est, const std::string& gt_name,
                                     const std::string& est_name, const TrajEvalSettings& s);
// The same for files: each a trajectory file or a scan with ground truth
// (eval::read_trajectory_or_scan).
TrajEvalResult evaluate_trajectory_files(const std::string& gt, const std::string& est, const TrajEvalSettings& s);

struct MeshEvalSettings {
  double threshold = eval::MeshEvalOptions{}.threshold_m;
  std::size_t samples = eval::MeshEvalOptions{}.samples;
  std::uint64_t seed = eval::MeshEvalOptions{}.seed;
  double crop_radius = 0.0;         // 0: none (a synth reference's own region unless no_crop)
  std::vector<double> crop_center;  // x, y, z; empty: the origin
  bool no_crop = false;

  static std::span<const Option<MeshEvalSettings>> options();
};

struct MeshEvalResult {
  eval::MeshEvaluation evaluation;
  nlohmann::json report;  // `objscan eval mesh --json`
};

// Accuracy, completeness and F-score of `est` against `ref` (PLY files, or
// synth:<scene> for a reference).
MeshEvalResult evaluate_mesh_files(const std::string& ref, const std::string& est, const MeshEvalSettings& s);

// "auto", "timestamp", "index"; InvalidArgument otherwise.
eval::Association parse_association(const std::string& text);

}  // namespace objscan::commands
