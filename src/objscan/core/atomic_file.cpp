#include "objscan/core/atomic_file.h"

#include <array>

#include <unistd.h>

#include "objscan/core/error.h"

namespace objscan {

AtomicFile::AtomicFile(const std::filesystem::path& path)
    : path_(path), tmp_(path.string() + ".tmp." + std::to_string(::getpid())) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw_for_file<IoError>(path.string(), "cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw_for_file<IoError>(path_.string(), "write failed (disk full?)");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw_for_file<IoError>(path_.string(), "cannot rename into place: {}", ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  AtomicFile f(path);
  f.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  f.commit();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_for_file<IoError>(path.string(), "cannot open for reading");
  // Read into place at the file's size (a stringstream copies a large mesh
  // several times over), then whatever follows (a file that grew; a pipe).
  std::string out;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) {
    out.resize(static_cast<std::size_t>(size));
    in.read(out.data(), static_cast<std::streamsize>(size));
    out.resize(static_cast<std::size_t>(in.gcount()));
  }
  std::array<char, 1 << 16> chunk;
  while (in.read(chunk.data(), chunk.size()) || in.gcount() > 0)
    out.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw_for_file<IoError>(path.string(), "read failed");
  return out;
}

}  // namespace objscan
