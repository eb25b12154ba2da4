#include "dataset_testing.h"

#include <zip.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "objscan/core/camera.h"
#include "objscan/core/error.h"
#include "objscan/io/redwood_writer.h"

namespace objscan::dataset::testing {

namespace fs = std::filesystem;

namespace {

void fill_frame(const ScanSpec& s, int i, ImageRgb8& color, ImageU16& depth) {
  const int valid_cols = static_cast<int>(std::lround(s.valid * s.width));
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      double z = 1.0 + 0.05 * std::sin(0.1 * x + 0.3 * s.seed) + 0.03 * std::cos(0.13 * y) + 0.002 * i;
      if (s.fast) z = (i % 2 == 0) ? 0.8 : 1.6;
      const bool valid = x >= s.width - valid_cols;
      depth(x, y) = valid ? static_cast<std::uint16_t>(std::lround(z * 1000.0)) : 0;
      color(x, y) = Rgb8{static_cast<std::uint8_t>((x * 255) / s.width),
                         static_cast<std::uint8_t>((y * 255) / s.height),
                         static_cast<std::uint8_t>((i * 20 + s.seed * 50) % 256)};
    }
}

std::vector<std::int64_t> timestamps(const ScanSpec& s) {
  std::vector<std::int64_t> t;
  const double step_us = 1e6 / s.fps;
  double now = 0;
  for (int i = 0; i < s.frames; ++i) {
    t.push_back(static_cast<std::int64_t>(std::lround(now)));
    now += step_us * (i == s.gap_after ? 11.0 : 1.0);
  }
  if (s.swap_times_at >= 0 && s.swap_times_at + 1 < s.frames)
    std::swap(t[static_cast<std::size_t>(s.swap_times_at)], t[static_cast<std::size_t>(s.swap_times_at) + 1]);
  return t;
}

void write_garbage(const fs::path& p) {
  std::ofstream out(p, std::ios::binary);
  out << "this is not a zip archive, it only has the name of one\n";
}

void write_empty_zip(const fs::path& p) {
  int err = 0;
  zip_t* z = zip_open(p.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) throw IoError("cannot create " + p.string());
  static const char kText[] = "no frames here\n";
  zip_source_t* src = zip_source_buffer(z, kText, sizeof kText - 1, 0);
  zip_file_add(z, "README.txt", src, ZIP_FL_OVERWRITE);
  if (zip_close(z) != 0) throw IoError("cannot write " + p.string());
}

}  // namespace

fs::path write_scan(const fs::path& zip, const ScanSpec& s) {
  PinholeCamera cam = PinholeCamera::primesense().scaled(static_cast<double>(s.width) / 640.0);
  cam.width = s.width;
  cam.height = s.height;
  io::RedwoodWriter w(zip, cam);
  ImageRgb8 color(s.width, s.height);
  ImageU16 depth(s.width, s.height);
  const auto t = timestamps(s);
  for (int i = 0; i < s.frames; ++i) {
    fill_frame(s, i, color, depth);
    w.add(color, depth, t[static_cast<std::size_t>(i)]);
  }
  w.close();
  return zip;
}

std::vector<BatchScan> write_batch_scans(const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<BatchScan> out;
  for (int k = 1; k <= 3; ++k) {
    ScanSpec s;
    s.seed = k;
    const std::string id = "ok" + std::to_string(k);
    out.push_back({id, write_scan(dir / (id + ".zip"), s), k == 3 ? "chair" : "car", "success"});
  }
  ScanSpec nodepth;
  nodepth.valid = 0.0;
  out.push_back({"nodepth", write_scan(dir / "nodepth.zip", nodepth), "car", "lost"});
  write_garbage(dir / "corrupt.zip");
  out.push_back({"corrupt", dir / "corrupt.zip", "chair", "failed"});
  write_empty_zip(dir / "empty.zip");
  out.push_back({"empty", dir / "empty.zip", "car", "failed"});
  return out;
}

std::string objscan_binary() {
  const char* b = std::getenv("OBJSCAN_BINARY");
  return b && *b ? std::string(b) : std::string(OBJSCAN_TEST_BINARY);
}

fs::path source_dir() {
  const char* s = std::getenv("OBJSCAN_SOURCE_DIR");
  return s && *s ? fs::path(s) : fs::path(OBJSCAN_TEST_SOURCE_DIR);
}

std::string test_job_command(const fs::path& runs_log, double sleep_s, int fill_kb) {
  return fmt::format("sh '{}' {{objscan}} {{scan}} {{out}} {{id}} '{}' {} {}",
                     (source_dir() / "tests/dataset/test_job.sh").string(), runs_log.string(), sleep_s, fill_kb);
}

std::size_t count_runs(const fs::path& runs_log, const std::string& id) {
  std::ifstream in(runs_log);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (line == id) ++n;
  return n;
}

}  // namespace objscan::dataset::testing
