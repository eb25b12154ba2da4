// FrameSource: one interface over every RGB-D sequence layout objscan reads,
// and open_frame_source(), which tells the layout from what the path holds:
//
//   redwood   a Redwood object scan (Choi et al. 2016, redwood-3dscan readme,
//             "File Format"): a zip, or a folder, with rgb/*.jpg and
//             depth/*.png named <frame>-<timestamp_us>; depth in mm;
//             PrimeSense intrinsics (525, 525, 319.5, 239.5). Sidecars next
//             to the scan (see redwood_format.h): <scan>.intrinsic.json and
//             <scan>.gt.log (ground truth).
//   tum       TUM RGB-D: rgb.txt and depth.txt (or associations.txt), optional
//             groundtruth.txt; depth / 5000 = m; rgb and depth associated by
//             nearest timestamp as TUM's associate.py does
//             (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats).
//   7scenes   7-Scenes / 3DMatch: frame-XXXXXX.color.jpg|png, .depth.png,
//             .pose.txt (4x4 camera-to-world), camera-intrinsics.txt here or
//             one folder up (else 585, 585, 320, 240); raw 0 and 65535 invalid.
//             A scene folder holding one seq-* folder opens that sequence.
//   open3d    Open3D / Redwood-indoor / ICL-NUIM: image/ or color/, and depth/,
//             files numbered by their name; an optional intrinsic JSON
//             (*intrinsic*.json or camera*.json, Open3D's format) and
//             trajectory.log (ground truth, pose k = k-th frame).
//   oni       an OpenNI2 recording (.oni, "NI10" signature: NiViewer,
//             OpenNI2's Recorder), played back by OpenNI2 itself (a build
//             with libopenni2); depth in mm, device timestamps, frames
//             numbered from 1, intrinsics from the recorded field of view.
//   bag       a RealSense recording (RealSense Viewer, librealsense's
//             recorder): ROS bag v2 (http://wiki.ros.org/Bags/Format/2.0),
//             chunks uncompressed, bz2 or lz4; the first Depth and Color
//             streams (/device_0/sensor_S/Depth_0/image/data, mono16), their
//             intrinsics (.../info/camera_info, K), depth units
//             (/device_0/sensor_S/option/Depth Units/value, metres per unit)
//             and extrinsics (.../tf/0); colour paired with depth by nearest
//             record time (tum_max_difference_s). Frame numbers are the depth
//             messages' positions; times the record times (realsense_reader.cpp).
//   klg       ElasticFusion / Kintinuous .klg: int32 frame count, then per
//             frame int64 timestamp (us), int32 depth size, int32 colour size,
//             depth (zlib or raw uint16 mm), colour (JPEG or raw RGB). 640x480
//             unless the colour JPEG says otherwise; ElasticFusion's default
//             intrinsics 528, 528, 320, 240 (klg_reader.cpp).
//   sens      ScanNet / BundleFusion .sens (SensorData.h, version 4): colour
//             and depth intrinsics and extrinsics, depth shift (units per
//             metre), per frame camera_to_world (ground truth; -inf = none),
//             timestamps (us), JPEG / PNG / raw colour and zlib / raw depth
//             (sens_reader.cpp).
// Colour and depth of the recordings come from two cameras: colour of
// another size is scaled to the depth size as it is decoded, and where the
// two differ (intrinsics, offset) color_registered() is false and
// color_camera() says where the colour camera is.
//
// Intrinsics: SourceOptions::camera, else SourceOptions::intrinsics_file,
// else the layout's file, else its default. The image size comes from the
// images (the first depth image): a file that states a size must match it,
// and a layout's default intrinsics (made for 640x480) are refused for other
// sizes. Depth scale: SourceOptions override, else the layout's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"

namespace objscan::io {

// The outcome of FrameSource::next.
enum class FrameStatus {
  kOk,        // the frame was read
  kBadFrame,  // this frame could not be read (message() says why); reading can go on
  kEnd,       // no more frames
};
std::string_view to_string(FrameStatus status);

enum class SourceFormat { kAuto, kRedwood, kTum, kSevenScenes, kOpen3d, kBag, kKlg, kSens, kOni };
// "auto", "redwood", "tum", "7scenes", "open3d", "bag", "klg", "sens", "oni";
// InvalidArgument otherwise.
SourceFormat parse_source_format(std::string_view name);

// Which of a scan's frames a source visits (--stride, --first, --last): the
// frames whose own number (RgbdFrame::index, as the reader gives it) is in
// [first, last], then every stride-th of those by position, starting with the
// first. Frames keep their index and timestamp; skipped ones are never decoded.
struct FrameSelection {
  std::int64_t stride = 1;            // keep every stride-th frame of the range (1 = all)
  std::optional<std::int64_t> first;  // lowest frame number kept, inclusive (none: from the scan's first)
  std::optional<std::int64_t> last;   // highest frame number kept, inclusive (none: to the scan's last)
  // True if every frame is kept (stride 1, no bounds).
  bool keeps_all() const { return stride == 1 && !first && !last; }
  // "frames 10..20, stride 3", "frames first..20" or "all frames", for messages.
  std::string describe() const;
  // Throws InvalidArgument if stride < 1 or first > last.
  void check() const;
};

struct SourceOptions {
  SourceFormat format = SourceFormat::kAuto;  // the layout to read; kAuto tells it from the path
  std::optional<PinholeCamera> camera;  // intrinsics override: fx, fy, cx, cy (size from the images)
  std::optional<std::filesystem::path> intrinsics_file;  // intrinsics from this file (intrinsics_io.h)
  std::optional<double> depth_scale_per_m;  // raw depth units per metre, overriding the layout's
  std::optional<std::vector<std::uint16_t>> invalid_depth_raw;  // raw "no depth" values (0 always added)
  double tum_max_difference_s = 0.02;  // TUM: largest |t_rgb - t_depth| of an association
  double tum_gt_max_gap_s = 0.1;  // TUM: interpolate ground truth between poses at most this far apart
  bool load_ground_truth = true;  // set RgbdFrame::world_from_camera_gt where the layout has it
  bool compute_intensity = true;  // fill RgbdFrame::intensity from the colour
  bool read_images = true;        // false: next() sets index, timestamp and ground truth only (a scan's poses)
  FrameSelection frames;          // the subset of frames to visit (default: all)
  // Throws InvalidArgument on unusable values (both camera and intrinsics_file set,
  // a non-positive scale or tolerance, a camera that fails PinholeCamera::check(),
  // a bad frame selection).
  void check() const;
};

// Where the colour camera of a source whose colour is not registered to
// depth is, as its recording says: the intrinsics of its images once scaled
// to the depth images' size (readers scale them), and the offset of the two
// cameras (their small relative rotation is neglected, as
// tracking::ColorRegistration does).
struct ColorCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels of an image of the depth camera's size
  Eigen::Vector3d depth_to_color_m =
      Eigen::Vector3d::Zero();  // a depth-camera point P is at P + this in the colour camera
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // "redwood-zip", "redwood-folder", "tum", "7scenes", "open3d", "realsense-bag", "klg", "sens", "oni".
  virtual std::string_view format_name() const = 0;
  // The path the source was opened from.
  virtual const std::filesystem::path& path() const = 0;
  // Intrinsics of the depth (and registered colour) images, with their size.
  virtual const PinholeCamera& camera() const = 0;
  // Where the intrinsics came from: "override", a file path, or "default (...)".
  virtual const std::string& camera_origin() const = 0;
  // Raw depth units per metre in use.
  virtual double depth_scale_per_m() const = 0;
  // The number of frames next() will visit (bad ones included, only those
  // selected), if known.
  virtual std::optional<std::size_t> frame_count() const = 0;
  // The frame selection in force (SourceOptions::frames); all frames by default.
  virtual const FrameSelection& selection() const;
  // Whether frames carry capture times (else timestamp_s is 0).
  virtual bool has_timestamps() const = 0;
  // Whether frames carry world_from_camera_gt (some may still lack it).
  virtual bool has_ground_truth() const = 0;
  // Whether the colour image is registered to depth (pixel (u, v) of both
  // sees the same point). False for raw Kinect v1 frames (7-Scenes), whose
  // colour comes from a second camera; tracking::ColorRegistration maps it.
  virtual bool color_registered() const { return true; }
  // The colour camera where color_registered() is false and the recording
  // says where it is (RealSense bags, .sens); none for raw Kinect v1 (7-Scenes).
  virtual std::optional<ColorCamera> color_camera() const { return std::nullopt; }

  // Reads the next frame into `frame`, reusing its image buffers. On kOk and
  // kBadFrame, frame.index and frame.timestamp_s name the frame; on kBadFrame
  // its images are unspecified and message() says what was wrong.
  virtual FrameStatus next(RgbdFrame& frame) = 0;
  // The message of the last kBadFrame (empty after kOk).
  virtual const std::string& message() const = 0;
  // Starts again at the first frame.
  virtual void reset() = 0;
  // Makes next() read the frame at `position` among those it visits (0 =
  // the first; frame_count() or more: next() gives kEnd). The listed layouts
  // jump there; the default resets and reads its way there.
  virtual void seek(std::size_t position);
};

// Opens the sequence at `path` (options.check() is called). Throws IoError
// when the path is missing or unreadable, FormatError naming the path and
// the expected layouts when it holds no scan, or when a file the layout
// needs (intrinsics, lists, trajectories) is malformed. options.frames is
// applied to the listed frames before anything is decoded (every layout
// lists its frames from file names first): InvalidArgument naming the path
// for a bad selection, FormatError naming it when no frame is selected.
std::unique_ptr<FrameSource> open_frame_source(const std::filesystem::path& path,
                                               const SourceOptions& options = {});

// True if `path` is a file that open_frame_source reads as a scan (a zip, a
// ROS bag, a .klg, .sens or .oni recording), told by its signature or extension
// without reading further; false for other files (trajectories, meshes).
bool is_scan_file(const std::filesystem::path& path);

}  // namespace objscan::io
