#include "objscan/io/sequence.h"

#include "objscan/core/error.h"
#include "objscan/io/decompress.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/raw_image.h"
#include "objscan/io/ros_messages.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::io::detail {

namespace {

// The intrinsics default of the layouts are for this size.
constexpr int kDefaultWidth = 640;
constexpr int kDefaultHeight = 480;

void apply_intrinsics(Sequence& seq, const SourceOptions& options) {
  if (options.camera) {
    const PinholeCamera& c = *options.camera;
    seq.camera.fx = c.fx;
    seq.camera.fy = c.fy;
    seq.camera.cx = c.cx;
    seq.camera.cy = c.cy;
    seq.camera_has_size = false;
    seq.camera_origin = "override";
  } else if (options.intrinsics_file) {
    const IntrinsicsFile f = read_intrinsics(*options.intrinsics_file);
    seq.camera = f.camera;
    seq.camera_has_size = f.has_size;
    seq.camera_origin = options.intrinsics_file->string();
  }
}

void apply_depth(Sequence& seq, const SourceOptions& options) {
  if (options.depth_scale_per_m) seq.depth.depth_scale_per_m = *options.depth_scale_per_m;
  // Raw 0 stays invalid whatever the list says (DepthDecoding::is_invalid).
  if (options.invalid_depth_raw) seq.depth.invalid_raw = *options.invalid_depth_raw;
  seq.depth.check();
}

void drop_ground_truth(Sequence& seq) {
  for (FrameEntry& e : seq.frames) {
    e.world_from_camera_gt.reset();
    e.pose_file.clear();
  }
  seq.has_ground_truth = false;
}

// The size of the depth images: the recording's, else that of the first
// depth image whose header reads.
ImageSize first_depth_size(Sequence& seq) {
  if (seq.frames.empty()) throw_for_file(seq.path.string(), "the {} scan has no frames", seq.format_name);
  if (seq.depth_size) return *seq.depth_size;
  Bytes bytes;
  std::string first_error;
  for (const FrameEntry& e : seq.frames) {
    if (e.depth.empty()) continue;
    try {
      seq.store->read(e.depth, bytes);
      const PngInfo info = read_png_info(bytes, seq.store->describe(e.depth));
      return {info.width, info.height};
    } catch (const Error& err) {
      if (first_error.empty()) first_error = err.what();
    }
  }
  if (first_error.empty())
    throw_for_file(seq.path.string(), "the {} scan has no depth images (colour only)", seq.format_name);
  throw_for_file(seq.path.string(), "no depth image is readable; the first error: {}", first_error);
}

// The colour camera at the depth size: pixel centres map as the scaling of
// scale_rgb_bilinear does (u_depth + 0.5 = (u_color + 0.5) * s).
void scale_color_camera(Sequence& seq) {
  if (!seq.native_color_camera) return;
  const NativeColorCamera& n = *seq.native_color_camera;
  const double sx = static_cast<double>(seq.camera.width) / n.size.width;
  const double sy = static_cast<double>(seq.camera.height) / n.size.height;
  seq.color_camera =
      ColorCamera{n.fx * sx, n.fy * sy, (n.cx + 0.5) * sx - 0.5, (n.cy + 0.5) * sy - 0.5, n.depth_to_color_m};
}

void set_camera_size(Sequence& seq, int width, int height) {
  PinholeCamera& c = seq.camera;
  if (seq.camera_has_size && (c.width != width || c.height != height))
    throw_for_file(seq.camera_origin, "intrinsics are for {}x{} images, but the depth images of {} are {}x{}",
                   c.width, c.height, seq.path.string(), width, height);
  if (seq.camera_origin.starts_with("default") &&
      (width != kDefaultWidth || height != kDefaultHeight))
    throw_for_file(seq.path.string(), "images are {}x{}, but the {} intrinsics are for {}x{}: give intrinsics "
                   "(an intrinsics file or fx, fy, cx, cy)", width, height, seq.camera_origin,
                   kDefaultWidth, kDefaultHeight);
  c.width = width;
  c.height = height;
  try {
    c.check();
  } catch (const InvalidArgument& e) {
    throw_for_file(seq.camera_origin, "{}", e.what());
  }
}

}  // namespace

void select_frames(Sequence& seq, const FrameSelection& selection) {
  selection.check();
  seq.selection = selection;
  if (selection.keeps_all() || seq.frames.empty()) return;  // an empty scan fails in finish_sequence
  const std::int64_t scan_first = seq.frames.front().index, scan_last = seq.frames.back().index;
  std::vector<FrameEntry> kept;
  std::int64_t position = 0;  // among the frames in [first, last]
  for (FrameEntry& e : seq.frames) {
    if ((selection.first && e.index < *selection.first) || (selection.last && e.index > *selection.last)) continue;
    if (position++ % selection.stride == 0) kept.push_back(std::move(e));
  }
  if (kept.empty())
    throw_for_file(seq.path.string(), "no frame selected ({}): the {} scan's frames are numbered {}..{}",
                   selection.describe(), seq.format_name, scan_first, scan_last);
  seq.frames = std::move(kept);
}

void finish_sequence(Sequence& seq, const SourceOptions& options) {
  apply_intrinsics(seq, options);
  apply_depth(seq, options);
  if (!options.load_ground_truth) drop_ground_truth(seq);
  const ImageSize size = first_depth_size(seq);
  if (!options.read_images) {
    // Poses only: intrinsics that do not fit the images harm nobody here.
    seq.camera.width = size.width;
    seq.camera.height = size.height;
    return;
  }
  set_camera_size(seq, size.width, size.height);
  scale_color_camera(seq);
}

SequenceSource::SequenceSource(Sequence seq, const SourceOptions& options)
    : seq_(std::move(seq)), compute_intensity_(options.compute_intensity), read_images_(options.read_images) {}

FrameStatus SequenceSource::bad(std::string message) {
  message_ = std::move(message);
  return FrameStatus::kBadFrame;
}

FrameStatus SequenceSource::next(RgbdFrame& frame) {
  message_.clear();
  if (next_ >= seq_.frames.size()) return FrameStatus::kEnd;
  const FrameEntry& e = seq_.frames[next_++];
  frame.index = e.index;
  frame.timestamp_s = e.timestamp_s;
  frame.world_from_camera_gt = e.world_from_camera_gt;
  if (e.depth.empty())
    return bad(fmt::format("{}: frame {} has colour but no depth image", seq_.store->describe(e.color),
                           e.index));
  if (e.color.empty())
    return bad(fmt::format("{}: frame {} has depth but no colour image", seq_.store->describe(e.depth),
                           e.index));
  try {
    if (read_images_)
      decode(e, frame);
    else if (!e.pose_file.empty())
      frame.world_from_camera_gt = read_matrix_pose(e.pose_file);
  } catch (const Error& err) {
    return bad(err.what());
  }
  return FrameStatus::kOk;
}

void SequenceSource::decode_depth(const FrameEntry& e) {
  seq_.store->read(e.depth, bytes_);
  seq_.store->describe_into(e.depth, name_);
  const PinholeCamera& cam = seq_.camera;
  const std::size_t raw_bytes = static_cast<std::size_t>(cam.width) * cam.height * 2;
  switch (seq_.depth_codec) {
    case DepthCodec::kPng:
      decode_png_u16(bytes_, raw_, name_);
      break;
    case DepthCodec::kRaw16:
      raw_u16_from_bytes(bytes_, cam.width, cam.height, raw_, name_);
      break;
    case DepthCodec::kRawOrZlib16:
      if (bytes_.size() == raw_bytes) {
        raw_u16_from_bytes(bytes_, cam.width, cam.height, raw_, name_);
        break;
      }
      [[fallthrough]];
    case DepthCodec::kZlib16:
      zlib_decompress(bytes_, raw_bytes, inflated_, name_);
      raw_u16_from_bytes(inflated_, cam.width, cam.height, raw_, name_);
      break;
    case DepthCodec::kRosImage:
      decode_ros_depth(bytes_, raw_, name_);
      break;
  }
}

void SequenceSource::decode_color(const FrameEntry& e, ImageRgb8& color) {
  seq_.store->read(e.color, bytes_);
  seq_.store->describe_into(e.color, name_);
  switch (seq_.color_codec) {
    case ColorCodec::kImageFile:
      io::decode_color(bytes_, color, name_);
      break;
    case ColorCodec::kRawRgb8:
    case ColorCodec::kRawRgb8OrImageFile: {
      const ImageSize s = seq_.color_size.value_or(ImageSize{seq_.camera.width, seq_.camera.height});
      const std::size_t raw = static_cast<std::size_t>(s.width) * s.height * 3;
      if (seq_.color_codec == ColorCodec::kRawRgb8 || bytes_.size() == raw)
        raw_rgb_from_bytes(bytes_, s.width, s.height, color, name_);
      else
        io::decode_color(bytes_, color, name_);
      break;
    }
    case ColorCodec::kRosImage:
      decode_ros_color(bytes_, color, name_);
      break;
  }
}

void SequenceSource::decode(const FrameEntry& e, RgbdFrame& frame) {
  const PinholeCamera& cam = seq_.camera;
  decode_depth(e);
  if (raw_.width() != cam.width || raw_.height() != cam.height)
    throw_for_file(name_, "depth image is {}x{}, the sequence's are {}x{}", raw_.width(), raw_.height(),
                   cam.width, cam.height);
  depth_raw_to_m(raw_, seq_.depth, frame.depth_m);
  if (seq_.native_color_camera) {
    // A second camera: its images are scaled to the depth size.
    decode_color(e, native_color_);
    const ImageSize n = seq_.native_color_camera->size;
    if (native_color_.width() != n.width || native_color_.height() != n.height)
      throw_for_file(name_, "colour image is {}x{}, the recording's colour stream is {}x{}", native_color_.width(),
                     native_color_.height(), n.width, n.height);
    scale_rgb_bilinear(native_color_, cam.width, cam.height, frame.color);
  } else {
    decode_color(e, frame.color);
  }
  if (frame.color.width() != cam.width || frame.color.height() != cam.height)
    throw_for_file(name_, "colour image is {}x{}, its depth image is {}x{}", frame.color.width(),
                   frame.color.height(), cam.width, cam.height);
  if (!e.pose_file.empty()) frame.world_from_camera_gt = read_matrix_pose(e.pose_file);
  if (compute_intensity_) to_intensity(frame.color, frame.intensity);
}

}  // namespace objscan::io::detail
