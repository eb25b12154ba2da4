// ScanNet / BundleFusion .sens files (ScanNet's SensReader, sensorData.h;
// little-endian, matrices row-major float32 4x4):
//   uint32 version (4), uint64 n + n bytes sensor name,
//   colour intrinsic, colour extrinsic, depth intrinsic, depth extrinsic,
//   int32 colour compression (0 raw RGB8, 1 PNG, 2 JPEG),
//   int32 depth compression (0 raw uint16, 1 zlib uint16, 2 occi: not read),
//   uint32 colour width, height, depth width, height, float32 depth shift
//   (raw units per metre, typically 1000), uint64 frame count, then per frame
//   camera_to_world (4x4; -inf where the pose is unknown), uint64 colour and
//   depth timestamps (microseconds), uint64 colour and depth byte counts, the
//   colour bytes, the depth bytes. (IMU frames follow; objscan ignores them.)
// Extrinsics map each camera to the base frame (ScanNet: the colour one is
// the identity, the depth one depth-to-colour). camera_to_world is the
// scan's ground truth; the depth timestamp each frame's time.
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/range_store.h"
#include "objscan/io/readers.h"

namespace objscan::io::detail {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kSensVersion = 4;
constexpr std::uint64_t kFrameHeaderBytes = 16 * 4 + 4 * 8;

struct SensHeader {
  Eigen::Matrix4d color_intrinsic, color_extrinsic, depth_intrinsic, depth_extrinsic;
  std::int32_t color_compression = 0, depth_compression = 0;
  ImageSize color_size, depth_size;
  float depth_shift = 0;
  std::uint64_t frames = 0;
  std::uint64_t end = 0;  // byte after the header
};

Eigen::Matrix4d read_matrix(ByteReader& r) {
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m(i, j) = r.read<float>();
  return m;
}

SensHeader read_header(const BinaryFile& file) {
  Bytes b;
  file.read_at(0, 12, b, "the header");
  std::uint32_t version;
  std::uint64_t name_len;
  std::memcpy(&version, b.data(), 4);
  std::memcpy(&name_len, b.data() + 4, 8);
  if (version != kSensVersion)
    throw_for_file(file.name(), ".sens version {}: objscan reads version {} (ScanNet's SensorData)", version,
                   kSensVersion);
  if (name_len > 4096) throw_for_file(file.name(), "sensor name of {} bytes: not a .sens file", name_len);
  const std::uint64_t rest = name_len + 4 * 64 + 2 * 4 + 4 * 4 + 4 + 8;
  file.read_at(12, rest, b, "the header");
  ByteReader r(b, file.name() + ": header");
  r.skip(name_len, "the sensor name");
  SensHeader h;
  h.color_intrinsic = read_matrix(r);
  h.color_extrinsic = read_matrix(r);
  h.depth_intrinsic = read_matrix(r);
  h.depth_extrinsic = read_matrix(r);
  h.color_compression = r.read<std::int32_t>();
  h.depth_compression = r.read<std::int32_t>();
  h.color_size = {static_cast<int>(r.read<std::uint32_t>()), static_cast<int>(r.read<std::uint32_t>())};
  h.depth_size = {static_cast<int>(r.read<std::uint32_t>()), static_cast<int>(r.read<std::uint32_t>())};
  h.depth_shift = r.read<float>();
  h.frames = r.read<std::uint64_t>();
  h.end = 12 + rest;
  for (const ImageSize& s : {h.color_size, h.depth_size})
    if (s.width <= 0 || s.height <= 0 || s.width > 1 << 15 || s.height > 1 << 15)
      throw_for_file(file.name(), "image size {}x{} in the header is not usable", s.width, s.height);
  if (!(h.depth_shift > 0) || !std::isfinite(h.depth_shift))
    throw_for_file(file.name(), "depth shift {} (units per metre) is not positive", h.depth_shift);
  return h;
}

void set_codecs(Sequence& seq, const SensHeader& h, const std::string& file) {
  switch (h.color_compression) {
    case 0:
      seq.color_codec = ColorCodec::kRawRgb8;
      break;
    case 1:
    case 2:
      seq.color_codec = ColorCodec::kImageFile;
      break;
    default:
      throw_for_file(file, "colour compression type {} is unknown (0 raw, 1 PNG, 2 JPEG)", h.color_compression);
  }
  switch (h.depth_compression) {
    case 0:
      seq.depth_codec = DepthCodec::kRaw16;
      break;
    case 1:
      seq.depth_codec = DepthCodec::kZlib16;
      break;
    case 2:
      throw_for_file(file, "depth compression occi_ushort (2) is not supported: export it as zlib or raw");
    default:
      throw_for_file(file, "depth compression type {} is unknown (0 raw, 1 zlib)", h.depth_compression);
  }
  seq.color_size = h.color_size;
}

// Colour as a second camera unless it is the depth camera.
void set_color_camera(Sequence& seq, const SensHeader& h) {
  const Eigen::Matrix4d& kc = h.color_intrinsic;
  const Eigen::Matrix4d color_from_depth = h.color_extrinsic.inverse() * h.depth_extrinsic;
  NativeColorCamera n{kc(0, 0), kc(1, 1), kc(0, 2), kc(1, 2), h.color_size, color_from_depth.block<3, 1>(0, 3)};
  const PinholeCamera& d = seq.camera;
  const bool same = n.size.width == h.depth_size.width && n.size.height == h.depth_size.height && n.fx == d.fx &&
                    n.fy == d.fy && n.cx == d.cx && n.cy == d.cy && n.depth_to_color_m.norm() < 1e-6;
  if (same) return;
  seq.native_color_camera = n;
  seq.color_registered = false;
}

void add_frames(Sequence& seq, const BinaryFile& file, RangeStore& store, const SensHeader& h, bool load_gt) {
  Bytes b;
  std::uint64_t at = h.end;
  for (std::uint64_t k = 0; k < h.frames; ++k) {
    if (at == file.size())
      throw_for_file(file.name(), "truncated: the header says {} frames, the file ends after {}", h.frames, k);
    file.read_at(at, kFrameHeaderBytes, b, fmt::format("the header of frame {}", k));
    ByteReader r(b, fmt::format("{}: frame {}", file.name(), k));
    const Eigen::Matrix4d camera_to_world = read_matrix(r);
    r.read<std::uint64_t>();  // colour timestamp
    const auto t_depth = r.read<std::uint64_t>();
    const auto color_bytes = r.read<std::uint64_t>();
    const auto depth_bytes = r.read<std::uint64_t>();
    const std::uint64_t color_at = at + kFrameHeaderBytes, depth_at = color_at + color_bytes;
    at = depth_at + depth_bytes;
    if (color_bytes > file.size() || depth_bytes > file.size() || at > file.size())
      throw_for_file(file.name(), "truncated: frame {} of {} needs bytes up to {}, but the file ends at {}", k,
                     h.frames, at, file.size());
    FrameEntry e;
    e.index = static_cast<std::int64_t>(k);
    e.timestamp_s = 1e-6 * static_cast<double>(t_depth);
    seq.has_timestamps = seq.has_timestamps || t_depth != 0;
    if (color_bytes > 0) e.color = store.add(fmt::format("frame {} colour", k), color_at, color_bytes);
    if (depth_bytes > 0) e.depth = store.add(fmt::format("frame {} depth", k), depth_at, depth_bytes);
    if (load_gt && camera_to_world.allFinite()) {
      e.world_from_camera_gt = pose_from_matrix(camera_to_world);
      seq.has_ground_truth = true;
    }
    seq.frames.push_back(std::move(e));
  }
}

}  // namespace

Sequence read_sens(const fs::path& path, const SourceOptions& options) {
  auto file = std::make_shared<BinaryFile>(path);
  const SensHeader h = read_header(*file);
  Sequence seq;
  seq.format_name = "sens";
  seq.path = path;
  auto store = std::make_unique<RangeStore>(file);
  set_codecs(seq, h, path.string());
  add_frames(seq, *file, *store, h, options.load_ground_truth);
  const Eigen::Matrix4d& kd = h.depth_intrinsic;
  seq.camera = PinholeCamera{kd(0, 0), kd(1, 1), kd(0, 2), kd(1, 2), h.depth_size.width, h.depth_size.height};
  seq.camera_has_size = true;
  seq.camera_origin = path.string() + ": depth intrinsic";
  seq.depth_size = h.depth_size;
  seq.depth.depth_scale_per_m = h.depth_shift;
  set_color_camera(seq, h);
  seq.store = std::move(store);
  return seq;
}

}  // namespace objscan::io::detail
