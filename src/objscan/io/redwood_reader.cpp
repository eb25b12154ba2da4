// Redwood object scans, as a zip (read in place) or a folder (redwood_format.h).
#include <map>

#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/readers.h"
#include "objscan/io/redwood_format.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::io::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kExpected =
    "expected a Redwood scan: rgb/*.jpg and depth/*.png named <frame>-<timestamp_us>";

bool is_image_name(std::string_view name) {
  return name.ends_with(".jpg") || name.ends_with(".jpeg") || name.ends_with(".png");
}

// Collects rgb/ and depth/ files into frames keyed by frame number.
class FrameLister {
 public:
  explicit FrameLister(const FileStore& store) : store_(store) {}

  // `entry`: the name in the store; `kind_dir`: "rgb" or "depth"; `file`: the file name.
  void add(const std::string& entry, std::string_view kind_dir, std::string_view file) {
    if (file.empty() || file.front() == '.' || !is_image_name(file)) return;  // hidden, thumbnails
    const auto name = parse_redwood_name(file);
    if (!name)
      throw_for_file(store_.describe(entry), "file name is not <frame>-<timestamp_us>.<jpg|png>");
    FrameEntry& e = frames_[name->frame];
    e.index = name->frame;
    std::string& slot = kind_dir == "rgb" ? e.color : e.depth;
    if (!slot.empty())
      throw_for_file(store_.describe(entry), "frame {} appears twice (also {})", name->frame, slot);
    slot = entry;
    // The depth image's time stamps the frame (the geometry); colour's if no depth.
    if (kind_dir == "depth" || e.depth.empty()) e.timestamp_s = static_cast<double>(name->timestamp_us) * 1e-6;
  }

  std::vector<FrameEntry> take() {
    std::vector<FrameEntry> out;
    out.reserve(frames_.size());
    for (auto& [number, e] : frames_) out.push_back(std::move(e));
    return out;
  }
  bool empty() const { return frames_.empty(); }

 private:
  const FileStore& store_;
  std::map<std::int64_t, FrameEntry> frames_;
};

Sequence make_sequence(const fs::path& path, std::string format_name) {
  Sequence seq;
  seq.format_name = std::move(format_name);
  seq.path = path;
  seq.camera = PinholeCamera::primesense();
  seq.camera_origin = "default (PrimeSense Carmine of the Redwood dataset)";
  seq.depth.depth_scale_per_m = 1000.0;  // millimetres
  seq.has_timestamps = true;
  return seq;
}

void attach_ground_truth(Sequence& seq, const fs::path& gt_path) {
  std::map<std::int64_t, Pose> by_frame;
  for (const StampedPose& p : read_log_trajectory(gt_path)) by_frame[p.index] = p.world_from_camera;
  for (FrameEntry& e : seq.frames) {
    const auto it = by_frame.find(e.index);
    if (it != by_frame.end()) e.world_from_camera_gt = it->second;
  }
  seq.has_ground_truth = true;
}

// A recording's sidecar says whether its colour is registered to depth.
void read_recording_sidecar(Sequence& seq, const fs::path& file) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw_for_file(file.string(), "recording sidecar is not JSON: {}", e.what());
  }
  const auto it = j.find("color_registered");
  if (it == j.end()) return;
  if (!it->is_boolean()) throw_for_file(file.string(), "\"color_registered\" must be true or false");
  seq.color_registered = it->get<bool>();
}

// Reads the sidecars next to the scan, if present.
void read_sidecars(Sequence& seq, bool load_ground_truth) {
  const fs::path intrinsics = redwood_sidecar(seq.path, kRedwoodIntrinsicsSuffix);
  if (fs::is_regular_file(intrinsics)) {
    const IntrinsicsFile f = read_intrinsics(intrinsics);
    seq.camera = f.camera;
    seq.camera_has_size = f.has_size;
    seq.camera_origin = intrinsics.string();
  }
  const fs::path gt = redwood_sidecar(seq.path, kRedwoodGroundTruthSuffix);
  if (load_ground_truth && fs::is_regular_file(gt)) attach_ground_truth(seq, gt);
  const fs::path recording = redwood_sidecar(seq.path, kRedwoodRecordingSuffix);
  if (fs::is_regular_file(recording)) read_recording_sidecar(seq, recording);
}

}  // namespace

Sequence read_redwood_zip(const fs::path& zip_path, const SourceOptions& options) {
  auto store = std::make_unique<ZipStore>(zip_path);
  FrameLister lister(*store);
  std::string prefix;  // the folder above rgb/ and depth/ inside the zip, if any
  bool have_prefix = false;
  for (const std::string& entry : store->entries()) {
    const std::size_t slash = entry.rfind('/');
    if (slash == std::string::npos) continue;
    const std::string dir = entry.substr(0, slash);
    const std::size_t dir_slash = dir.rfind('/');
    const std::string kind = dir_slash == std::string::npos ? dir : dir.substr(dir_slash + 1);
    if (kind != "rgb" && kind != "depth") continue;
    const std::string this_prefix = dir.substr(0, dir.size() - kind.size());
    if (this_prefix.starts_with("__MACOSX")) continue;
    if (have_prefix && this_prefix != prefix)
      throw_for_file(zip_path.string(), "holds more than one scan (\"{}\" and \"{}\")", prefix, this_prefix);
    prefix = this_prefix;
    have_prefix = true;
    lister.add(entry, kind, std::string_view(entry).substr(slash + 1));
  }
  if (lister.empty()) throw_for_file(zip_path.string(), "zip holds no scan: {}", kExpected);
  Sequence seq = make_sequence(zip_path, "redwood-zip");
  seq.frames = lister.take();
  seq.store = std::move(store);
  read_sidecars(seq, options.load_ground_truth);
  return seq;
}

Sequence read_redwood_folder(const fs::path& folder, const SourceOptions& options) {
  auto store = std::make_unique<FolderStore>(folder);
  FrameLister lister(*store);
  for (const char* kind : {"rgb", "depth"})
    if (fs::is_directory(folder / kind))
      for (const std::string& file : list_files(folder / kind))
        lister.add(std::string(kind) + "/" + file, kind, file);
  if (lister.empty()) throw_for_file(folder.string(), "folder holds no scan: {}", kExpected);
  Sequence seq = make_sequence(folder, "redwood-folder");
  seq.frames = lister.take();
  seq.store = std::move(store);
  read_sidecars(seq, options.load_ground_truth);
  return seq;
}

bool looks_like_redwood_folder(const fs::path& folder) {
  if (!fs::is_directory(folder / "rgb") || !fs::is_directory(folder / "depth")) return false;
  for (const char* kind : {"depth", "rgb"})
    for (const std::string& f : list_files(folder / kind))
      if (parse_redwood_name(f)) return true;
  return false;
}

}  // namespace objscan::io::detail
