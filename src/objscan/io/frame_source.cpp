// open_frame_source: tells the layout from what the path holds, then hands
// the listed frames to SequenceSource (sequence.h).
#include "objscan/io/frame_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "objscan/core/error.h"
#include "objscan/io/readers.h"

namespace objscan::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLayouts =
    "expected a scan: a Redwood zip or folder (rgb/, depth/), a TUM RGB-D folder (rgb.txt, depth.txt), "
    "a 7-Scenes/3DMatch folder (frame-XXXXXX.depth.png), an Open3D folder (image/ or color/, depth/), "
    "a RealSense .bag, an ElasticFusion .klg, a ScanNet .sens or an OpenNI2 .oni recording";

// What a scan file is, by its first bytes (zip, ROS bag) or its extension
// (.klg has no signature; .sens starts with a version number).
SourceFormat file_format(const fs::path& file) {
  if (detail::is_zip_file(file)) return SourceFormat::kRedwood;
  if (detail::is_rosbag_file(file)) return SourceFormat::kBag;
  if (detail::looks_like_oni(file)) return SourceFormat::kOni;
  const std::string ext = file.extension().string();
  if (ext == ".sens") return SourceFormat::kSens;
  if (ext == ".klg") return SourceFormat::kKlg;
  return SourceFormat::kAuto;
}

detail::Sequence read_folder(const fs::path& folder, const SourceOptions& options) {
  using namespace detail;
  // The name lives for the whole function: with folder.string() as the
  // temporary argument of the throws below, clang 14's ASan reported a
  // stack-use-after-scope, on successful reads too (taken for a false
  // positive: its optimised code loads a case's temporary on the normal
  // path; GCC's ASan reports nothing).
  const std::string name = folder.string();
  switch (options.format) {
    case SourceFormat::kRedwood: return read_redwood_folder(folder, options);
    case SourceFormat::kTum: return read_tum(folder, options);
    case SourceFormat::kSevenScenes: return read_seven_scenes(folder, options);
    case SourceFormat::kOpen3d: return read_open3d(folder, options);
    case SourceFormat::kBag:
    case SourceFormat::kKlg:
    case SourceFormat::kSens:
    case SourceFormat::kOni:
      throw_for_file(name, "is a folder; this format is a recording file");
    case SourceFormat::kAuto: break;
  }
  // TUM first: its rgb/ and depth/ folders would look like Redwood's.
  if (looks_like_tum(folder)) return read_tum(folder, options);
  if (looks_like_seven_scenes(folder)) return read_seven_scenes(folder, options);
  if (looks_like_redwood_folder(folder)) return read_redwood_folder(folder, options);
  if (looks_like_open3d(folder)) return read_open3d(folder, options);
  throw_for_file(name, "folder holds no scan: {}", kLayouts);
}

detail::Sequence read_scan_file(const fs::path& file, const SourceOptions& options) {
  SourceFormat format = options.format;
  if (format == SourceFormat::kAuto) format = file_format(file);
  switch (format) {
    case SourceFormat::kRedwood:
      if (!detail::is_zip_file(file)) throw_for_file(file.string(), "not a zip archive: {}", kLayouts);
      return detail::read_redwood_zip(file, options);
    case SourceFormat::kBag:
      return detail::read_realsense_bag(file, options);
    case SourceFormat::kKlg:
      return detail::read_klg(file, options);
    case SourceFormat::kSens:
      return detail::read_sens(file, options);
    case SourceFormat::kAuto:
      throw_for_file(file.string(), "not a zip archive, nor a recording (.bag, .klg, .sens, .oni): {}", kLayouts);
    case SourceFormat::kOni:  // a FrameSource of its own (open_frame_source)
    case SourceFormat::kTum:
    case SourceFormat::kSevenScenes:
    case SourceFormat::kOpen3d:
      break;
  }
  throw_for_file(file.string(), "is a file; this layout is read from a folder");
}

}  // namespace

std::string_view to_string(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk: return "ok";
    case FrameStatus::kBadFrame: return "bad frame";
    case FrameStatus::kEnd: return "end";
  }
  return "?";
}

SourceFormat parse_source_format(std::string_view name) {
  if (name == "auto") return SourceFormat::kAuto;
  if (name == "redwood") return SourceFormat::kRedwood;
  if (name == "tum") return SourceFormat::kTum;
  if (name == "7scenes") return SourceFormat::kSevenScenes;
  if (name == "open3d") return SourceFormat::kOpen3d;
  if (name == "bag") return SourceFormat::kBag;
  if (name == "klg") return SourceFormat::kKlg;
  if (name == "sens") return SourceFormat::kSens;
  if (name == "oni") return SourceFormat::kOni;
  throw InvalidArgument(
      fmt::format("unknown scan format \"{}\" (auto, redwood, tum, 7scenes, open3d, bag, klg, sens, oni)", name));
}

std::string FrameSelection::describe() const {
  if (keeps_all()) return "all frames";
  std::string range = "frames ";
  range += first ? std::to_string(*first) : std::string("first");
  range += "..";
  range += last ? std::to_string(*last) : std::string("last");
  return stride == 1 ? range : fmt::format("{}, stride {}", range, stride);
}

void FrameSelection::check() const {
  require(stride >= 1, "frame stride {} must be at least 1", stride);
  require(!first || !last || *first <= *last, "first frame {} is after the last frame {}", first.value_or(0),
          last.value_or(0));
}

void FrameSource::seek(std::size_t position) {
  reset();
  RgbdFrame skipped;
  for (std::size_t i = 0; i < position && next(skipped) != FrameStatus::kEnd; ++i) {
  }
}

const FrameSelection& FrameSource::selection() const {
  static const FrameSelection kAll;
  return kAll;
}

void SourceOptions::check() const {
  frames.check();
  require(!(camera && intrinsics_file), "give intrinsics either as values or as a file, not both");
  if (camera) camera->check();
  require(!depth_scale_per_m || (std::isfinite(*depth_scale_per_m) && *depth_scale_per_m > 0),
          "depth scale {} (raw units per metre) must be positive", depth_scale_per_m.value_or(0));
  require(tum_max_difference_s > 0 && std::isfinite(tum_max_difference_s),
          "TUM association tolerance {} s must be positive", tum_max_difference_s);
  require(tum_gt_max_gap_s >= 0 && std::isfinite(tum_gt_max_gap_s),
          "TUM ground-truth gap {} s must not be negative", tum_gt_max_gap_s);
}

std::unique_ptr<FrameSource> open_frame_source(const fs::path& path, const SourceOptions& options) {
  try {
    options.frames.check();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: {}", path.string(), e.what()));
  }
  options.check();
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw_for_file<IoError>(path.string(), "no such file or folder");
  // OpenNI2 plays .oni recordings itself: a source of its own, not a list of files.
  if (!fs::is_directory(st) &&
      (options.format == SourceFormat::kAuto ? file_format(path) : options.format) == SourceFormat::kOni)
    return detail::open_oni(path, options);
  detail::Sequence seq = fs::is_directory(st) ? read_folder(path, options) : read_scan_file(path, options);
  // Before finish_sequence, so that even the size probe reads a selected frame.
  detail::select_frames(seq, options.frames);
  detail::finish_sequence(seq, options);
  return std::make_unique<detail::SequenceSource>(std::move(seq), options);
}

bool is_scan_file(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && file_format(path) != SourceFormat::kAuto;
}

namespace detail {

std::vector<std::string> list_files(const fs::path& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) names.push_back(it->path().filename().string());
  if (ec) throw_for_file<IoError>(folder.string(), "cannot list the folder: {}", ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

bool is_zip_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[4] = {};
  if (!in.read(sig, 4)) return false;
  // Local file header, or the end-of-central-directory record of an empty zip.
  return sig[0] == 'P' && sig[1] == 'K' && ((sig[2] == 3 && sig[3] == 4) || (sig[2] == 5 && sig[3] == 6));
}

}  // namespace detail

}  // namespace objscan::io
