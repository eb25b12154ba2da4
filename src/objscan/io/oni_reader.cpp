// .oni recordings (OpenNI2's own format, written by NiViewer, OpenNI2's
// Recorder and the PrimeSense tools) as a FrameSource, read through
// OpenNI2's file playback in manual mode (oni_stream.h): every frame, in the
// file's order, at whatever rate the reader goes. OpenNI decodes each frame
// (its codecs: uncompressed, 16z, JPEG), so frames outside the selection are
// read and dropped, not skipped unread as in the other layouts.
#include <cmath>
#include <fstream>

#include "objscan/core/error.h"
#include "objscan/io/depth.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/oni_stream.h"
#include "objscan/io/readers.h"

namespace objscan::io::detail {

namespace {

namespace fs = std::filesystem;

// Each wait for a frame of a file; OpenNI2's player hands frames over at once
// in manual mode, so a wait this long means the recording ended.
constexpr int kReadTimeoutMs = 3000;

class OniSource final : public FrameSource {
 public:
  OniSource(fs::path path, const SourceOptions& options) : path_(std::move(path)), options_(options) {
    open();
    camera_ = stream_->info().camera;
    camera_origin_ = stream_->info().camera_origin;
    apply_intrinsics();
    depth_.depth_scale_per_m = options.depth_scale_per_m.value_or(1000.0);  // OpenNI depth is in mm
    if (options.invalid_depth_raw) depth_.invalid_raw = *options.invalid_depth_raw;
    depth_.check();
    count_selected();
  }

  std::string_view format_name() const override { return "oni"; }
  const fs::path& path() const override { return path_; }
  const PinholeCamera& camera() const override { return camera_; }
  const std::string& camera_origin() const override { return camera_origin_; }
  double depth_scale_per_m() const override { return depth_.depth_scale_per_m; }
  std::optional<std::size_t> frame_count() const override { return count_; }
  const FrameSelection& selection() const override { return options_.frames; }
  bool has_timestamps() const override { return true; }
  bool has_ground_truth() const override { return false; }
  bool color_registered() const override { return stream_->info().color_registered; }
  const std::string& message() const override { return message_; }

  void reset() override {
    stream_.reset();
    open();
    position_ = 0;
  }

  FrameStatus next(RgbdFrame& frame) override {
    message_.clear();
    const FrameSelection& sel = options_.frames;
    for (;;) {
      if (stream_->read(pair_, kReadTimeoutMs) != OniRead::kOk) return FrameStatus::kEnd;
      if (sel.last && pair_.frame > *sel.last) return FrameStatus::kEnd;
      if (sel.first && pair_.frame < *sel.first) continue;
      if (position_++ % sel.stride == 0) break;
    }
    frame.index = pair_.frame;
    frame.timestamp_s = static_cast<double>(pair_.timestamp_us) * 1e-6;
    frame.world_from_camera_gt.reset();
    if (!pair_.has_color) {
      message_ =
          fmt::format("{}: depth frame {} has no colour frame within half a frame period", path_.string(), pair_.frame);
      return FrameStatus::kBadFrame;
    }
    if (!options_.read_images) return FrameStatus::kOk;
    depth_raw_to_m(pair_.depth_mm, depth_, frame.depth_m);
    frame.color = pair_.color;
    if (options_.compute_intensity) to_intensity(frame.color, frame.intensity);
    return FrameStatus::kOk;
  }

 private:
  void open() {
    OniStreamOptions o;
    o.playback_speed = -1.0;  // manual: one frame per read, none lost
    try {
      stream_ = OniStream::open_file(path_, o);
    } catch (const IoError&) {
      throw;
    } catch (const Error& e) {
      throw FormatError(e.what());
    }
  }

  // --camera / --intrinsics override the recording's field of view.
  void apply_intrinsics() {
    const int w = camera_.width, h = camera_.height;
    if (options_.camera) {
      camera_.fx = options_.camera->fx;
      camera_.fy = options_.camera->fy;
      camera_.cx = options_.camera->cx;
      camera_.cy = options_.camera->cy;
      camera_origin_ = "override";
    } else if (options_.intrinsics_file) {
      const IntrinsicsFile f = read_intrinsics(*options_.intrinsics_file);
      if (f.has_size && (f.camera.width != w || f.camera.height != h))
        throw_for_file(options_.intrinsics_file->string(),
                       "intrinsics are for {}x{} images, but the frames of {} are {}x{}", f.camera.width,
                       f.camera.height, path_.string(), w, h);
      camera_ = f.camera;
      camera_origin_ = options_.intrinsics_file->string();
    }
    camera_.width = w;
    camera_.height = h;
    camera_.check();
  }

  // Frames are numbered 1..N in a recording (OpenNI's frame index).
  void count_selected() {
    const auto n = stream_->info().frames;
    if (!n) return;
    const FrameSelection& sel = options_.frames;
    const std::int64_t first = std::max<std::int64_t>(1, sel.first.value_or(1));
    const std::int64_t last = std::min<std::int64_t>(static_cast<std::int64_t>(*n), sel.last.value_or(*n));
    if (last < first) {
      if (sel.keeps_all()) throw_for_file(path_.string(), "the recording has no depth frames");
      throw_for_file(path_.string(), "no frame selected ({}): the recording's frames are numbered 1..{}",
                     sel.describe(), *n);
    }
    count_ = static_cast<std::size_t>((last - first) / sel.stride + 1);
  }

  fs::path path_;
  SourceOptions options_;
  std::unique_ptr<OniStream> stream_;
  PinholeCamera camera_;
  std::string camera_origin_;
  DepthDecoding depth_;
  std::optional<std::size_t> count_;
  std::int64_t position_ = 0;  // frames in [first, last] seen so far (for the stride)
  OniPair pair_;
  std::string message_;
};

}  // namespace

bool looks_like_oni(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && magic[0] == 'N' && magic[1] == 'I' && magic[2] == '1' && magic[3] == '0';
}

std::unique_ptr<FrameSource> open_oni(const fs::path& file, const SourceOptions& options) {
  return std::make_unique<OniSource>(file, options);
}

}  // namespace objscan::io::detail
