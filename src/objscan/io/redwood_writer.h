// RedwoodWriter: writes an RGB-D sequence as a Redwood object scan
// (redwood_format.h): a zip with rgb/NNNNNNN-TTTTTTTTTTTT.jpg and
// depth/NNNNNNN-TTTTTTTTTTTT.png (16-bit, mm), so that synthetic scans are
// stored in the dataset's own format.
//
// Incremental: add() encodes a frame and writes its two files to a staging
// folder next to the zip ("<zip>.parts.<pid>"), so memory does not grow with
// the scan; close() builds the zip (entries stored uncompressed: JPEG and
// PNG are compressed already) under a temporary name and renames it into
// place. Until close() succeeds nothing exists under the final name; the
// destructor of an unclosed writer removes everything it made.
//
// Ground truth and intrinsics travel as sidecars written by close() before
// the zip (a present zip means a complete scan): <scan>.gt.log when frames
// carry world_from_camera poses (all or none must), <scan>.intrinsic.json
// when the camera is not the PrimeSense default. The reader picks both up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/trajectory.h"
#include "objscan/io/image_codec.h"

namespace objscan::io {

struct RedwoodWriterOptions {
  int jpeg_quality = 95;  // colour JPEG quality, 1 to 100
  int png_compression_level = 3;  // zlib level of the depth PNGs, 0 to 9 (3: ~2x faster than 6, ~25% larger)
  std::int64_t first_frame_number = 1;  // number of the first frame (the dataset counts from 1)
  // Throws InvalidArgument on values outside their ranges.
  void check() const;
};

// Builds the Redwood zip `zip_path` from frames whose files lie in a folder
// of the same layout: for each name "<frame>-<timestamp_us>" of `names`,
// folder/rgb/<name>.jpg and folder/depth/<name>.png. Entries are stored
// (JPEG and PNG are compressed already) with a fixed time, so the same files
// give the same bytes. Written under a temporary name and renamed into place:
// throws IoError on failure, and then nothing is left under zip_path.
// (RedwoodWriter::close and the recorder of `objscan record` both use it.)
void write_redwood_zip(const std::filesystem::path& zip_path, const std::filesystem::path& folder,
                       std::span<const std::string> names);

class RedwoodWriter {
 public:
  // `zip_path` must end in ".zip". Throws IoError if its folder is not writable.
  RedwoodWriter(std::filesystem::path zip_path, const PinholeCamera& camera,
                const RedwoodWriterOptions& options = {});
  ~RedwoodWriter();
  RedwoodWriter(const RedwoodWriter&) = delete;
  RedwoodWriter& operator=(const RedwoodWriter&) = delete;

  // Adds the next frame: colour and depth (mm) of the camera's size, taken at
  // timestamp_us (>= 0). Throws InvalidArgument on a size mismatch, a negative
  // time, or ground truth on some frames only.
  void add(const ImageRgb8& color, const ImageU16& depth_mm, std::int64_t timestamp_us,
           const std::optional<Pose>& world_from_camera_gt = std::nullopt);
  // Adds an RgbdFrame: depth_m rounded to mm (depth_m_to_raw), time from
  // timestamp_s, ground truth from world_from_camera_gt.
  void add(const RgbdFrame& frame);
  // Writes the sidecars and the zip. Throws IoError on failure (then nothing
  // is left under the zip's name). Adding after close() is an error.
  void close();

  std::size_t frame_count() const { return names_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write_part(const std::string& name, const Bytes& bytes);
  void write_sidecars();
  void remove_staging() noexcept;

  std::filesystem::path path_;
  std::filesystem::path staging_;
  PinholeCamera camera_;
  RedwoodWriterOptions options_;
  std::vector<std::string> names_;  // "<frame>-<timestamp_us>" of each frame added
  Trajectory ground_truth_;
  bool closed_ = false;
  Bytes color_bytes_, depth_bytes_;  // encoded images (reused)
  ImageU16 depth_mm_;                // converted depth (reused)
};

}  // namespace objscan::io
