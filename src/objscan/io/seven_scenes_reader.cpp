// 7-Scenes (Shotton et al. 2013) and 3DMatch (Zeng et al. 2017) sequences:
// frame-XXXXXX.color.jpg (or .color.png), frame-XXXXXX.depth.png (mm; 0 and
// 65535 invalid), frame-XXXXXX.pose.txt (4x4 camera-to-world), and
// camera-intrinsics.txt (3x3 K) in the sequence folder or the scene folder above.
#include <algorithm>
#include <map>

#include "objscan/core/error.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/readers.h"
#include "objscan/io/text_lines.h"

namespace objscan::io::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIntrinsicsName = "camera-intrinsics.txt";

struct FrameFile {
  std::int64_t index = 0;
  std::string kind;  // "color", "depth", "pose"
};

// "frame-000123.depth.png" -> {123, "depth"}.
std::optional<FrameFile> parse_frame_file(std::string_view name) {
  if (!name.starts_with("frame-")) return std::nullopt;
  name.remove_prefix(6);
  const std::size_t dot = name.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  FrameFile f;
  if (!parse_integer(name.substr(0, dot), f.index) || f.index < 0) return std::nullopt;
  const std::string_view rest = name.substr(dot);
  if (rest == ".color.jpg" || rest == ".color.png") f.kind = "color";
  else if (rest == ".depth.png") f.kind = "depth";
  else if (rest == ".pose.txt") f.kind = "pose";
  else return std::nullopt;
  return f;
}

bool has_depth_frames(const fs::path& folder) {
  for (const std::string& name : list_files(folder)) {
    const auto f = parse_frame_file(name);
    if (f && f->kind == "depth") return true;
  }
  return false;
}

// The seq-* folders of a scene folder, sorted.
std::vector<fs::path> sequence_folders(const fs::path& scene) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(scene, ec))
    if (d.is_directory(ec) && d.path().filename().string().starts_with("seq-") && has_depth_frames(d.path()))
      out.push_back(d.path());
  if (ec) throw_for_file<IoError>(scene.string(), "cannot list the folder: {}", ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

void read_intrinsics_near(Sequence& seq, const fs::path& folder) {
  for (const fs::path& p : {folder / kIntrinsicsName, folder.parent_path() / kIntrinsicsName}) {
    if (!fs::is_regular_file(p)) continue;
    seq.camera = read_intrinsics(p).camera;
    seq.camera_origin = p.string();
    return;
  }
}

void list_frames(Sequence& seq, const fs::path& folder, bool load_ground_truth) {
  std::map<std::int64_t, FrameEntry> frames;
  for (const std::string& name : list_files(folder)) {
    const auto f = parse_frame_file(name);
    if (!f) continue;
    FrameEntry& e = frames[f->index];
    e.index = f->index;
    if (f->kind == "color") {
      if (!e.color.empty())
        throw_for_file((folder / name).string(), "frame {} has two colour images (also {})", f->index, e.color);
      e.color = name;
    } else if (f->kind == "depth") {
      e.depth = name;
    } else if (load_ground_truth) {
      e.pose_file = folder / name;
      seq.has_ground_truth = true;
    }
  }
  for (auto& [index, e] : frames)
    if (!e.color.empty() || !e.depth.empty()) seq.frames.push_back(std::move(e));
}

}  // namespace

bool looks_like_seven_scenes(const fs::path& folder) {
  return has_depth_frames(folder) || !sequence_folders(folder).empty();
}

Sequence read_seven_scenes(const fs::path& path, const SourceOptions& options) {
  fs::path folder = path;
  if (!has_depth_frames(folder)) {
    const std::vector<fs::path> seqs = sequence_folders(folder);
    if (seqs.empty())
      throw_for_file(path.string(), "expected 7-Scenes frames (frame-XXXXXX.depth.png) or seq-* folders");
    if (seqs.size() > 1)
      throw_for_file(path.string(), "scene has {} sequences ({}, ...): open one of them", seqs.size(),
                     seqs.front().filename().string());
    folder = seqs.front();
  }
  Sequence seq;
  seq.format_name = "7scenes";
  seq.path = path;
  seq.store = std::make_unique<FolderStore>(folder);
  seq.camera = PinholeCamera{585.0, 585.0, 320.0, 240.0, 640, 480};
  seq.camera_origin = "default (7-Scenes Kinect: 585, 585, 320, 240)";
  seq.depth.depth_scale_per_m = 1000.0;
  seq.depth.invalid_raw = {0, 65535};
  seq.has_timestamps = false;
  read_intrinsics_near(seq, folder);
  // Kinect v1 depth intrinsics mean raw Kinect v1 frames (7-Scenes, and the
  // 3DMatch scenes taken from it): colour from the second camera, unregistered.
  const PinholeCamera& c = seq.camera;
  seq.color_registered = !(c.fx == 585.0 && c.fy == 585.0 && c.cx == 320.0 && c.cy == 240.0);
  list_frames(seq, folder, options.load_ground_truth);
  return seq;
}

}  // namespace objscan::io::detail
