// ElasticFusion / Kintinuous .klg logs (ElasticFusion's RawLogReader, Logger2):
//   int32 frame count, then per frame
//     int64 timestamp (microseconds), int32 depth size, int32 image size,
//     depth: raw 640x480 uint16 (mm) if depth size is 640*480*2, else that
//            buffer zlib-compressed;
//     image: raw 640x480 RGB8 if image size is 640*480*3, JPEG if other
//            and > 0, none if 0.
// The logs carry no size or intrinsics: ElasticFusion assumes 640x480 and
// fx = fy = 528, cx = 320, cy = 240 unless told. objscan takes the size from
// the first colour JPEG (a log of another size then reads too; its
// intrinsics must be given) and those defaults at 640x480. Frame numbers are
// positions; a frame without colour is a bad frame.
#include <cstring>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/range_store.h"
#include "objscan/io/readers.h"

namespace objscan::io::detail {

namespace fs = std::filesystem;

namespace {

constexpr ImageSize kElasticFusionSize{640, 480};
constexpr std::uint64_t kFrameHeaderBytes = 8 + 4 + 4;

struct KlgFrame {
  std::int64_t timestamp_us = 0;
  std::uint64_t depth_offset = 0, depth_size = 0;
  std::uint64_t color_offset = 0, color_size = 0;
};

std::vector<KlgFrame> list_frames(const BinaryFile& file) {
  Bytes b;
  file.read_at(0, 4, b, "the frame count");
  std::int32_t count;
  std::memcpy(&count, b.data(), 4);
  if (count < 0) throw_for_file(file.name(), "frame count {} is negative: not a .klg log", count);
  std::vector<KlgFrame> frames;
  std::uint64_t at = 4;
  for (std::int32_t k = 0; k < count; ++k) {
    if (at == file.size())
      throw_for_file(file.name(), "truncated: the log says {} frames, the file ends after {}", count, k);
    file.read_at(at, kFrameHeaderBytes, b, fmt::format("the header of frame {}", k));
    KlgFrame f;
    std::int32_t depth_size, color_size;
    std::memcpy(&f.timestamp_us, b.data(), 8);
    std::memcpy(&depth_size, b.data() + 8, 4);
    std::memcpy(&color_size, b.data() + 12, 4);
    if (depth_size <= 0 || color_size < 0)
      throw_for_file(file.name(), "frame {} (byte {}): depth size {} and image size {} are not valid", k, at,
                     depth_size, color_size);
    f.depth_offset = at + kFrameHeaderBytes;
    f.depth_size = static_cast<std::uint64_t>(depth_size);
    f.color_offset = f.depth_offset + f.depth_size;
    f.color_size = static_cast<std::uint64_t>(color_size);
    at = f.color_offset + f.color_size;
    if (at > file.size())
      throw_for_file(file.name(), "truncated: frame {} of {} needs bytes up to {}, but the file ends at {}", k, count,
                     at, file.size());
    frames.push_back(f);
  }
  return frames;
}

// The frame size: the first colour JPEG's, else ElasticFusion's 640x480.
ImageSize frame_size(const BinaryFile& file, const std::vector<KlgFrame>& frames) {
  const std::uint64_t raw_color = 640ull * 480 * 3;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const KlgFrame& f = frames[k];
    if (f.color_size == 0 || f.color_size == raw_color) continue;
    Bytes bytes;
    file.read_at(f.color_offset, f.color_size, bytes, fmt::format("the image of frame {}", k));
    ImageRgb8 color;
    decode_color(bytes, color, fmt::format("{}:frame {} colour", file.name(), k));
    return {color.width(), color.height()};
  }
  return kElasticFusionSize;
}

}  // namespace

Sequence read_klg(const fs::path& path, const SourceOptions& options) {
  (void)options;
  auto file = std::make_shared<BinaryFile>(path);
  const std::vector<KlgFrame> frames = list_frames(*file);
  Sequence seq;
  seq.format_name = "klg";
  seq.path = path;
  auto store = std::make_unique<RangeStore>(file);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const KlgFrame& f = frames[k];
    FrameEntry e;
    e.index = static_cast<std::int64_t>(k);
    e.timestamp_s = 1e-6 * static_cast<double>(f.timestamp_us);
    seq.has_timestamps = seq.has_timestamps || f.timestamp_us != 0;
    e.depth = store->add(fmt::format("frame {} depth", k), f.depth_offset, f.depth_size);
    if (f.color_size > 0) e.color = store->add(fmt::format("frame {} colour", k), f.color_offset, f.color_size);
    seq.frames.push_back(std::move(e));
  }
  seq.depth_size = frames.empty() ? kElasticFusionSize : frame_size(*file, frames);
  seq.depth_codec = DepthCodec::kRawOrZlib16;
  seq.color_codec = ColorCodec::kRawRgb8OrImageFile;
  seq.camera = PinholeCamera{528.0, 528.0, 320.0, 240.0, 640, 480};
  seq.camera_origin = "default (ElasticFusion: 528, 528, 320, 240)";
  seq.depth.depth_scale_per_m = 1000.0;
  seq.store = std::move(store);
  return seq;
}

}  // namespace objscan::io::detail
