// Reading binary recordings (.bag, .klg, .sens): a file read at offsets,
// and a bounds-checked little-endian cursor over bytes. Every error names
// the file (or the record in it) and says what is missing where, so a
// truncated recording is one clear FormatError, never a crash.
#pragma once

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

#include "objscan/io/image_codec.h"

namespace objscan::io::detail {

static_assert(std::endian::native == std::endian::little, "the recording readers assume a little-endian host");

// A file opened for reading at offsets (pread), shareable by readers of one
// thread. Throws IoError naming the file if it cannot be opened.
class BinaryFile {
 public:
  explicit BinaryFile(const std::filesystem::path& path);
  ~BinaryFile();
  BinaryFile(const BinaryFile&) = delete;
  BinaryFile& operator=(const BinaryFile&) = delete;

  const std::string& name() const { return name_; }
  std::uint64_t size() const { return size_; }
  // Reads `n` bytes at `offset` into `out` (resized). Throws FormatError
  // naming the file and `what` if the file ends first, IoError on a read error.
  void read_at(std::uint64_t offset, std::size_t n, Bytes& out, std::string_view what) const;

 private:
  std::string name_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// Little-endian fields from a byte buffer. `name` starts every error
// ("scan.bag: chunk at byte 4117: ..."); reads past the end throw FormatError.
class ByteReader {
 public:
  ByteReader(ByteSpan bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {}

  template <typename T>
  T read() {
    static_assert(std::is_arithmetic_v<T>);
    T v;
    std::memcpy(&v, take(sizeof(T), "a number").data(), sizeof(T));
    return v;
  }
  // The next n bytes (a view into the buffer).
  ByteSpan take(std::size_t n, std::string_view what);
  // A string of n bytes.
  std::string string(std::size_t n, std::string_view what);
  // A ROS string or array length (uint32) followed by that many bytes.
  std::string ros_string(std::string_view what) { return string(read<std::uint32_t>(), what); }
  void skip(std::size_t n, std::string_view what) { take(n, what); }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& name() const { return name_; }

 private:
  ByteSpan bytes_;
  std::string name_;
  std::size_t pos_ = 0;
};

}  // namespace objscan::io::detail
