// The building block every reader shares: a layout reader only lists the
// frames (a Sequence: file names in a FileStore, timestamps, ground truth,
// the layout's camera and depth defaults, how its bytes are encoded);
// SequenceSource then decodes them one by one into reused buffers. The
// folder layouts store image files; the recordings (.bag, .klg, .sens) store
// raw or compressed buffers inside one file, which their FileStore hands out
// by name. Internal to io (frame_source.h is the API).
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/se3.h"
#include "objscan/io/depth.h"
#include "objscan/io/file_store.h"
#include "objscan/io/frame_source.h"

namespace objscan::io::detail {

struct FrameEntry {
  std::int64_t index = 0;    // frame number in the sequence
  double timestamp_s = 0.0;  // capture time, or 0
  std::string color;         // file in the store; empty = the frame has no colour
  std::string depth;         // file in the store; empty = the frame has no depth
  std::filesystem::path pose_file;  // a 4x4 pose file read with the frame (7-Scenes), or empty
  std::optional<Pose> world_from_camera_gt;  // ground truth known at open
};

// How a frame's stored depth bytes become a raw depth image.
enum class DepthCodec {
  kPng,          // a 16-bit greyscale PNG file
  kRaw16,        // depth_size pixels of little-endian uint16, row-major (.klg, .sens raw_ushort)
  kZlib16,       // the same, as a zlib stream (.sens zlib_ushort)
  kRawOrZlib16,  // kRaw16 if the bytes are exactly that size, else kZlib16 (ElasticFusion's .klg rule)
  kRosImage,     // a sensor_msgs/Image message, mono16 or 16UC1 (RealSense .bag; ros_messages.h)
};

// How a frame's stored colour bytes become an RGB image.
enum class ColorCodec {
  kImageFile,           // a PNG or JPEG file, told by its signature
  kRawRgb8,             // color_size pixels of RGB8, row-major (.sens raw)
  kRawRgb8OrImageFile,  // kRawRgb8 if the bytes are exactly that size, else kImageFile (.klg)
  kRosImage,            // a sensor_msgs/Image message: rgb8, bgr8, rgba8, bgra8 or mono8 (RealSense .bag)
};

struct ImageSize {
  int width = 0;
  int height = 0;
};

// A colour camera that is not the depth camera, at its own image size (the
// recording's values; finish_sequence scales them to the depth size).
struct NativeColorCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  ImageSize size;                                              // the colour images' size
  Eigen::Vector3d depth_to_color_m = Eigen::Vector3d::Zero();  // FrameSource::ColorCamera
};

struct Sequence {
  std::string format_name;      // FrameSource::format_name()
  std::filesystem::path path;   // what was opened
  std::unique_ptr<FileStore> store;
  std::vector<FrameEntry> frames;  // in reading order
  PinholeCamera camera;         // the layout's intrinsics (size set by finish_sequence)
  bool camera_has_size = false; // camera's width/height are known (not a 640x480 default)
  std::string camera_origin;    // where the intrinsics came from
  DepthDecoding depth;          // the layout's depth scale and invalid values
  bool has_timestamps = false;
  bool has_ground_truth = false;
  bool color_registered = true; // FrameSource::color_registered()
  FrameSelection selection;     // applied by select_frames (FrameSource::selection())
  DepthCodec depth_codec = DepthCodec::kPng;
  ColorCodec color_codec = ColorCodec::kImageFile;
  std::optional<ImageSize> depth_size;  // known from the recording (else read from the first depth image)
  std::optional<ImageSize> color_size;  // the raw colour's size (kRawRgb8); else the decoded image's
  // Set when colour and depth are separate cameras: colour is scaled to the
  // depth size as it is decoded, and FrameSource::color_camera() tells
  // where it is (finish_sequence sets color_camera from it).
  std::optional<NativeColorCamera> native_color_camera;
  std::optional<ColorCamera> color_camera;  // native_color_camera at the depth size
};

// Keeps the frames `selection` names (frame_source.h, FrameSelection) and
// records it in seq.selection. Only the list changes: no file is read, so
// skipped frames cost nothing in any layout. Throws FormatError naming the
// scan if no frame is selected.
void select_frames(Sequence& seq, const FrameSelection& selection);

// Applies the options (intrinsics, depth scale, invalid values, ground truth
// off) and reads the size of the first depth image: the camera's size. Throws
// FormatError if the sequence has no frame with depth, or if the intrinsics
// are for another image size (unless options.read_images is false).
void finish_sequence(Sequence& seq, const SourceOptions& options);

class SequenceSource final : public FrameSource {
 public:
  SequenceSource(Sequence seq, const SourceOptions& options);

  std::string_view format_name() const override { return seq_.format_name; }
  const std::filesystem::path& path() const override { return seq_.path; }
  const PinholeCamera& camera() const override { return seq_.camera; }
  const std::string& camera_origin() const override { return seq_.camera_origin; }
  double depth_scale_per_m() const override { return seq_.depth.depth_scale_per_m; }
  std::optional<std::size_t> frame_count() const override { return seq_.frames.size(); }
  const FrameSelection& selection() const override { return seq_.selection; }
  bool has_timestamps() const override { return seq_.has_timestamps; }
  bool has_ground_truth() const override { return seq_.has_ground_truth; }
  bool color_registered() const override { return seq_.color_registered; }
  std::optional<ColorCamera> color_camera() const override { return seq_.color_camera; }
  FrameStatus next(RgbdFrame& frame) override;
  const std::string& message() const override { return message_; }
  void reset() override { next_ = 0; }
  void seek(std::size_t position) override { next_ = std::min(position, seq_.frames.size()); }

 private:
  FrameStatus bad(std::string message);
  void decode(const FrameEntry& entry, RgbdFrame& frame);
  void decode_depth(const FrameEntry& entry);
  void decode_color(const FrameEntry& entry, ImageRgb8& color);

  Sequence seq_;
  bool compute_intensity_;
  bool read_images_;
  std::size_t next_ = 0;
  std::string message_;
  Bytes bytes_;      // the file being decoded (reused)
  std::string name_; // its name for messages (reused)
  ImageU16 raw_;     // raw depth (reused)
  Bytes inflated_;   // decompressed depth (reused)
  ImageRgb8 native_color_;  // colour at its own size before scaling (reused)
};

}  // namespace objscan::io::detail
