#include "objscan/eval/ground_truth.h"

#include <algorithm>
#include <charconv>
#include <string>
#include <vector>

#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::eval {

namespace fs = std::filesystem;

namespace {

// The frame number of "frame-XXXXXX.pose.txt", or -1 for other names.
std::int64_t pose_file_index(const std::string& name) {
  constexpr std::string_view kPrefix = "frame-", kSuffix = ".pose.txt";
  if (name.size() <= kPrefix.size() + kSuffix.size() || !name.starts_with(kPrefix) || !name.ends_with(kSuffix))
    return -1;
  const char* begin = name.data() + kPrefix.size();
  const char* end = name.data() + name.size() - kSuffix.size();
  std::int64_t index = -1;
  const auto r = std::from_chars(begin, end, index);
  return r.ec == std::errc() && r.ptr == end ? index : -1;
}

std::vector<std::pair<std::int64_t, fs::path>> pose_files(const fs::path& folder) {
  std::vector<std::pair<std::int64_t, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::int64_t i = pose_file_index(entry.path().filename().string());
    if (i >= 0 && entry.is_regular_file()) files.emplace_back(i, entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The only seq-* subfolder of a 7-Scenes scene folder, or an empty path.
fs::path single_sequence(const fs::path& folder) {
  fs::path found;
  int n = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_directory() && entry.path().filename().string().starts_with("seq-")) {
      found = entry.path();
      ++n;
    }
  return n == 1 ? found : fs::path();
}

// A TUM RGB-D sequence (its frame lists), not a folder holding only groundtruth.txt.
bool is_tum_scan(const fs::path& folder) {
  return fs::is_regular_file(folder / "associations.txt") ||
         (fs::is_regular_file(folder / "rgb.txt") && fs::is_regular_file(folder / "depth.txt"));
}

// Ground truth carried by the frames of any scan the frame readers open:
// each pose with its frame's index and timestamp, so that an estimate pairs
// with it by either. Poses and names only: no image is decoded.
Trajectory read_frame_ground_truth(const fs::path& path) {
  io::SourceOptions options;
  options.compute_intensity = false;
  options.read_images = false;
  const auto source = io::open_frame_source(path, options);
  if (!source->has_ground_truth())
    throw_for_file(path.string(), "the scan ({}) carries no ground-truth poses", source->format_name());
  Trajectory traj;
  RgbdFrame frame;
  for (io::FrameStatus s; (s = source->next(frame)) != io::FrameStatus::kEnd;) {
    if (s != io::FrameStatus::kOk || !frame.world_from_camera_gt) continue;
    const double t = source->has_timestamps() ? frame.timestamp_s : static_cast<double>(frame.index);
    traj.push_back({t, frame.index, *frame.world_from_camera_gt});
  }
  if (traj.empty()) throw_for_file(path.string(), "no frame of the scan has a ground-truth pose");
  return traj;
}

}  // namespace

Trajectory read_pose_folder(const fs::path& folder) {
  const auto files = pose_files(folder);
  if (files.empty()) throw_for_file(folder.string(), "no frame-XXXXXX.pose.txt files");
  Trajectory traj;
  for (const auto& [index, path] : files)
    traj.push_back({static_cast<double>(index), index, io::read_matrix_pose(path)});
  return traj;
}

Trajectory read_trajectory_or_scan(const fs::path& path) {
  if (!fs::exists(path)) throw_for_file<IoError>(path.string(), "no such file or folder");
  if (!fs::is_directory(path)) {
    // A scan in one file (a zip, a .sens or other recording) carries its own poses.
    if (io::is_scan_file(path)) return read_frame_ground_truth(path);
    return io::read_trajectory(path);
  }
  // A TUM sequence: groundtruth.txt at its frames' times (io's TUM reader
  // interpolates it), which gives the poses the frames' numbers too, so a
  // .log estimate (frame numbers, no time) pairs as well as a TUM one.
  if (is_tum_scan(path)) return read_frame_ground_truth(path);
  if (fs::is_regular_file(path / "groundtruth.txt")) return io::read_tum_trajectory(path / "groundtruth.txt");
  if (!pose_files(path).empty()) return read_pose_folder(path);
  if (const fs::path seq = single_sequence(path); !seq.empty() && !pose_files(seq).empty())
    return read_pose_folder(seq);
  if (fs::is_regular_file(path / "trajectory.log")) return io::read_log_trajectory(path / "trajectory.log");
  return read_frame_ground_truth(path);
}

}  // namespace objscan::eval
