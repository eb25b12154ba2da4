// Trajectories for evaluation from files or from a scan's own ground truth.
#pragma once

#include <filesystem>

#include "objscan/core/trajectory.h"

namespace objscan::eval {

// Reads a trajectory from:
//   * a file: TUM (timestamp tx ty tz qx qy qz qw) or .log (io/trajectory_io.h);
//   * a TUM sequence folder (rgb.txt and depth.txt, or associations.txt):
//     groundtruth.txt interpolated at each frame's time (io's TUM reader),
//     with the frame's index and timestamp; a folder with only
//     groundtruth.txt, or the file itself: its poses as they are (TUM's
//     own evaluation pairs those by nearest stamp);
//   * a 7-Scenes / 3DMatch folder of frame-XXXXXX.pose.txt files (or a scene
//     folder holding exactly one seq-*): index and timestamp = XXXXXX;
//   * a folder with trajectory.log (Open3D / ICL-NUIM layouts);
//   * any other scan io::open_frame_source opens (a Redwood zip or folder
//     with its .gt.log sidecar): the frames' world_from_camera_gt, with their
//     index and timestamp (no image is decoded).
// Throws IoError if the path is missing, FormatError if it holds no poses.
Trajectory read_trajectory_or_scan(const std::filesystem::path& path);

// The poses of a folder of frame-XXXXXX.pose.txt files, in frame order.
// Throws FormatError if there are none or one is malformed.
Trajectory read_pose_folder(const std::filesystem::path& folder);

}  // namespace objscan::eval
