#include "objscan/capture/disk.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <sys/statvfs.h>
#include <unistd.h>

#include "objscan/core/error.h"

namespace objscan::capture {

namespace fs = std::filesystem;

void write_whole_file(const fs::path& file, std::string_view bytes) {
  const fs::path tmp = file.string() + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw_for_file<IoError>(file.string(), "cannot write: {}", std::strerror(errno));
  // Flushed to the device before the rename: after a power loss a frame's
  // name exists only over whole bytes (the recovery still checks each file).
  const bool wrote = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
                     ::fdatasync(::fileno(f)) == 0;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  const int close_errno = errno;
  if (!wrote || !closed) {
    std::remove(tmp.c_str());
    throw_for_file<IoError>(file.string(), "write failed: {}", std::strerror(wrote ? close_errno : write_errno));
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw_for_file<IoError>(file.string(), "cannot rename into place: {}", std::strerror(e));
  }
}

std::uint64_t free_bytes(const fs::path& path) {
  struct statvfs s {};
  if (::statvfs(path.c_str(), &s) != 0)
    throw_for_file<IoError>(path.string(), "cannot tell the free space: {}", std::strerror(errno));
  return static_cast<std::uint64_t>(s.f_bavail) * s.f_frsize;
}

bool is_temporary_file(std::string_view name) { return name.ends_with(".tmp"); }

}  // namespace objscan::capture
