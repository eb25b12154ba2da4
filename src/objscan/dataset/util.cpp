#include "objscan/dataset/util.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"

namespace objscan::dataset {

namespace fs = std::filesystem;

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf.data(), static_cast<int>(ms));
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "localhost";
  std::string h = buf.data();
  if (const auto dot = h.find('.'); dot != std::string::npos) h.resize(dot);
  return h;
}

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

void fnv_bytes(std::uint64_t& h, const char* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= kFnvPrime;
  }
}

void fnv_file(std::uint64_t& h, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw_for_file<IoError>(file.string(), "cannot open for reading");
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    fnv_bytes(h, buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw_for_file<IoError>(file.string(), "read failed");
}

std::vector<fs::path> sorted_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::string content_hash(const fs::path& path) {
  std::uint64_t h = kFnvOffset;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    for (const auto& rel : sorted_files(path)) {
      const std::string name = rel.generic_string();
      fnv_bytes(h, name.data(), name.size() + 1);
      fnv_file(h, path / rel);
    }
  } else if (fs::is_regular_file(path, ec)) {
    fnv_file(h, path);
  } else {
    throw_for_file<IoError>(path.string(), "does not exist");
  }
  return fmt::format("{:016x}", h);
}

std::uintmax_t disk_size(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    const auto n = fs::file_size(path, ec);
    if (ec) throw_for_file<IoError>(path.string(), "cannot stat: {}", ec.message());
    return n;
  }
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(path))
    if (e.is_regular_file()) total += e.file_size();
  return total;
}

nlohmann::json read_json_file(const fs::path& path) {
  const std::string text = read_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for a number too large
    throw_for_file<FormatError>(path.string(), "not valid JSON: {}", e.what());
  }
}

}  // namespace objscan::dataset
