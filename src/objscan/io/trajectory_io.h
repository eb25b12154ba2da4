// Trajectory files.
//   TUM:      "timestamp tx ty tz qx qy qz qw" per line, '#' comments
//             (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats).
//             objscan's writer puts "# frame N" (StampedPose::index) on the
//             line before each pose; the reader gives such a pose index N, and
//             the poses of other files their position (0, 1, ...).
//   .log:     Redwood / Open3D: per pose a line "id id frame" then 4 rows of a
//             4x4 world_from_camera matrix.
//   7-Scenes: one 4x4 camera-to-world matrix per frame-XXXXXX.pose.txt.
// Readers throw FormatError naming the file and line on malformed input, and
// on a file with no poses. Writers are atomic (AtomicFile).
#pragma once

#include <filesystem>

#include "objscan/core/se3.h"
#include "objscan/core/trajectory.h"

namespace objscan::io {

enum class TrajectoryFormat { kTum, kLog };

// FormatError also if some poses have a "# frame N" line and others not.
Trajectory read_tum_trajectory(const std::filesystem::path& path);
void write_tum_trajectory(const std::filesystem::path& path, const Trajectory& traj);

// .log has no timestamps: timestamp_s is set to the frame number, index too.
Trajectory read_log_trajectory(const std::filesystem::path& path);
void write_log_trajectory(const std::filesystem::path& path, const Trajectory& traj);

// A 4x4 matrix in a text file (7-Scenes/3DMatch pose.txt), rotation projected onto SO(3).
Pose read_matrix_pose(const std::filesystem::path& path);

// By extension (.log -> kLog, anything else -> kTum) or content sniffing.
TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path);
Trajectory read_trajectory(const std::filesystem::path& path);
void write_trajectory(const std::filesystem::path& path, const Trajectory& traj);

}  // namespace objscan::io
