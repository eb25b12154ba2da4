#include "objscan/io/redwood_writer.h"

#include <unistd.h>
#include <zip.h>

#include <cmath>
#include <fstream>

#include "objscan/core/error.h"
#include "objscan/io/depth.h"
#include "objscan/io/intrinsics_io.h"
#include "objscan/io/redwood_format.h"
#include "objscan/io/trajectory_io.h"

namespace objscan::io {

namespace fs = std::filesystem;

namespace {

// Every entry gets this modification time (2016-01-01), so that the same
// frames give the same zip bytes.
constexpr std::time_t kEntryTime = 1451606400;

// Adds staging file `file` as zip entry `entry`, stored uncompressed.
void add_entry(zip_t* z, const fs::path& file, const std::string& entry, const fs::path& zip_path) {
  zip_source_t* src = zip_source_file(z, file.c_str(), 0, -1);
  if (!src) throw_for_file<IoError>(zip_path.string(), "cannot add {}: {}", file.string(), zip_strerror(z));
  const zip_int64_t index = zip_file_add(z, entry.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
  if (index < 0) {
    zip_source_free(src);
    throw_for_file<IoError>(zip_path.string(), "cannot add entry {}: {}", entry, zip_strerror(z));
  }
  const auto i = static_cast<zip_uint64_t>(index);
  if (zip_set_file_compression(z, i, ZIP_CM_STORE, 0) != 0 || zip_file_set_mtime(z, i, kEntryTime, 0) != 0)
    throw_for_file<IoError>(zip_path.string(), "cannot set up entry {}: {}", entry, zip_strerror(z));
}

}  // namespace

void write_redwood_zip(const fs::path& zip_path, const fs::path& folder, std::span<const std::string> names) {
  const fs::path tmp = zip_path.string() + ".tmp." + std::to_string(::getpid());
  int code = 0;
  zip_t* z = zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!z) throw_for_file<IoError>(tmp.string(), "cannot create zip (libzip error {})", code);
  try {
    // The folders get the fixed time too (libzip stamps them with "now"),
    // so the same frames give the same bytes.
    for (const char* dir : {"rgb", "depth"}) {
      const zip_int64_t d = zip_dir_add(z, dir, ZIP_FL_ENC_UTF_8);
      if (d < 0 || zip_file_set_mtime(z, static_cast<zip_uint64_t>(d), kEntryTime, 0) != 0)
        throw_for_file<IoError>(zip_path.string(), "cannot add folder {}: {}", dir, zip_strerror(z));
    }
    for (const std::string& base : names) {
      add_entry(z, folder / "rgb" / (base + ".jpg"), "rgb/" + base + ".jpg", zip_path);
      add_entry(z, folder / "depth" / (base + ".png"), "depth/" + base + ".png", zip_path);
    }
  } catch (...) {
    zip_discard(z);
    throw;
  }
  if (zip_close(z) != 0) {
    const std::string why = zip_strerror(z);
    zip_discard(z);
    std::error_code ec;
    fs::remove(tmp, ec);
    throw_for_file<IoError>(zip_path.string(), "cannot write zip: {}", why);
  }
  std::error_code ec;
  fs::rename(tmp, zip_path, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove(tmp, ec);
    throw_for_file<IoError>(zip_path.string(), "cannot rename the zip into place: {}", why);
  }
}

void RedwoodWriterOptions::check() const {
  require(jpeg_quality >= 1 && jpeg_quality <= 100, "JPEG quality {} is outside [1, 100]", jpeg_quality);
  require(png_compression_level >= 0 && png_compression_level <= 9,
          "PNG compression level {} is outside [0, 9]", png_compression_level);
  require(first_frame_number >= 0, "first frame number {} must not be negative", first_frame_number);
}

RedwoodWriter::RedwoodWriter(fs::path zip_path, const PinholeCamera& camera,
                             const RedwoodWriterOptions& options)
    : path_(std::move(zip_path)), camera_(camera), options_(options) {
  options_.check();
  camera_.check();
  require(path_.extension() == ".zip", "Redwood scan {}: the file name must end in .zip", path_.string());
  staging_ = path_.string() + ".parts." + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (!fs::create_directories(staging_ / "rgb", ec) || !fs::create_directories(staging_ / "depth", ec))
    throw_for_file<IoError>(path_.string(), "cannot create the staging folder {}: {}", staging_.string(),
                            ec.message());
}

RedwoodWriter::~RedwoodWriter() { remove_staging(); }

void RedwoodWriter::remove_staging() noexcept {
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void RedwoodWriter::write_part(const std::string& name, const Bytes& bytes) {
  const fs::path p = staging_ / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw_for_file<IoError>(p.string(), "write failed (disk full?)");
}

void RedwoodWriter::add(const ImageRgb8& color, const ImageU16& depth_mm, std::int64_t timestamp_us,
                        const std::optional<Pose>& world_from_camera_gt) {
  require(!closed_, "Redwood scan {}: add() after close()", path_.string());
  require(color.width() == camera_.width && color.height() == camera_.height &&
              depth_mm.width() == camera_.width && depth_mm.height() == camera_.height,
          "Redwood scan {}: colour {}x{} and depth {}x{} must both be the camera's {}x{}", path_.string(),
          color.width(), color.height(), depth_mm.width(), depth_mm.height(), camera_.width, camera_.height);
  require(timestamp_us >= 0, "Redwood scan {}: timestamp {} us is negative", path_.string(), timestamp_us);
  if (!names_.empty())
    require(world_from_camera_gt.has_value() == !ground_truth_.empty(),
            "Redwood scan {}: frame {} {} ground truth but the first frame {} (all frames or none)",
            path_.string(), names_.size(), world_from_camera_gt ? "has" : "lacks",
            world_from_camera_gt ? "did not" : "did");
  const std::int64_t number = options_.first_frame_number + static_cast<std::int64_t>(names_.size());
  const std::string base = redwood_name(number, timestamp_us, "");
  encode_jpeg(color, color_bytes_, {options_.jpeg_quality, true});
  // No PNG row filter: on real 16-bit depth (7-Scenes) it gives both smaller
  // files and 2x faster encoding than adaptive filtering (bench_io).
  encode_png_u16(depth_mm, depth_bytes_, {options_.png_compression_level, false});
  write_part("rgb/" + base + ".jpg", color_bytes_);
  write_part("depth/" + base + ".png", depth_bytes_);
  if (world_from_camera_gt)
    ground_truth_.push_back({static_cast<double>(timestamp_us) * 1e-6, number, *world_from_camera_gt});
  names_.push_back(base);
}

void RedwoodWriter::add(const RgbdFrame& frame) {
  depth_m_to_raw(frame.depth_m, 1000.0, depth_mm_);
  require(std::isfinite(frame.timestamp_s), "Redwood scan {}: timestamp is not finite", path_.string());
  add(frame.color, depth_mm_, std::llround(frame.timestamp_s * 1e6), frame.world_from_camera_gt);
}

void RedwoodWriter::write_sidecars() {
  if (!ground_truth_.empty()) write_log_trajectory(redwood_sidecar(path_, kRedwoodGroundTruthSuffix), ground_truth_);
  if (!(camera_ == PinholeCamera::primesense()))
    write_open3d_intrinsics(redwood_sidecar(path_, kRedwoodIntrinsicsSuffix), camera_);
}

void RedwoodWriter::close() {
  require(!closed_, "Redwood scan {}: close() called twice", path_.string());
  require(!names_.empty(), "Redwood scan {}: no frames were added", path_.string());
  write_sidecars();
  write_redwood_zip(path_, staging_, names_);
  closed_ = true;
  remove_staging();
}

}  // namespace objscan::io
