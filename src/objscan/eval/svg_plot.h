// An SVG picture of a trajectory evaluation, written with plain string
// formatting: on the left the top view (the plane of the two axes along
// which the ground truth extends most, same scale on both) of the ground
// truth and the aligned estimate, on the right the ATE of every matched pose
// over time, with its RMSE dashed. Each panel has a legend naming its lines
// and ticks with values on both axes. Time is in seconds from the first
// matched pose where the poses carry capture times (has_time), else the axis
// is the frame number.
#pragma once

#include <filesystem>
#include <string>

#include "objscan/core/trajectory.h"
#include "objscan/eval/trajectory_eval.h"

namespace objscan::eval {

// The SVG document for evaluation `e` of `est` against `gt`.
std::string trajectory_plot_svg(const Trajectory& gt, const Trajectory& est, const TrajectoryEvaluation& e);

// Writes trajectory_plot_svg atomically. Throws IoError if it cannot.
void write_trajectory_plot(const std::filesystem::path& path, const Trajectory& gt, const Trajectory& est,
                           const TrajectoryEvaluation& e);

}  // namespace objscan::eval
