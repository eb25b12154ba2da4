#include "objscan/io/binary_file.h"

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "objscan/core/error.h"

namespace objscan::io::detail {

BinaryFile::BinaryFile(const std::filesystem::path& path) : name_(path.string()) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw_for_file<IoError>(name_, "cannot open: {}", std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    ::close(fd_);
    throw_for_file<IoError>(name_, "cannot stat: {}", std::strerror(err));
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

BinaryFile::~BinaryFile() {
  if (fd_ >= 0) ::close(fd_);
}

void BinaryFile::read_at(std::uint64_t offset, std::size_t n, Bytes& out, std::string_view what) const {
  if (offset > size_ || n > size_ - offset)
    throw_for_file(name_, "truncated: {} needs bytes {}..{}, but the file ends at {}", what, offset, offset + n, size_);
  out.resize(n);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw_for_file<IoError>(name_, "read error at byte {}: {}", offset + done, std::strerror(errno));
    if (got == 0) throw_for_file(name_, "truncated: {} ends at byte {}", what, offset + done);
    done += static_cast<std::size_t>(got);
  }
}

ByteSpan ByteReader::take(std::size_t n, std::string_view what) {
  if (n > remaining())
    throw_for_file(name_, "truncated: {} needs {} bytes at byte {}, only {} left", what, n, pos_, remaining());
  const ByteSpan s = bytes_.subspan(pos_, n);
  pos_ += n;
  return s;
}

std::string ByteReader::string(std::size_t n, std::string_view what) {
  const ByteSpan s = take(n, what);
  return std::string(reinterpret_cast<const char*>(s.data()), s.size());
}

}  // namespace objscan::io::detail
