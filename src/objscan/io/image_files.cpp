// Format sniffing and the file-level helpers of image_codec.h.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"

namespace objscan::io {

namespace {

void write_bytes(const std::filesystem::path& path, const Bytes& bytes) {
  AtomicFile f(path);
  f.stream().write(reinterpret_cast<const char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size()));
  f.commit();
}

}  // namespace

ImageFileType sniff_image_type(ByteSpan bytes) {
  static constexpr std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) return ImageFileType::kPng;
  // JPEG: SOI marker FF D8 followed by another marker.
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
    return ImageFileType::kJpeg;
  return ImageFileType::kUnknown;
}

void decode_color(ByteSpan bytes, ImageRgb8& out, const std::string& name) {
  switch (sniff_image_type(bytes)) {
    case ImageFileType::kPng: return decode_png_rgb(bytes, out, name);
    case ImageFileType::kJpeg: return decode_jpeg_rgb(bytes, out, name);
    case ImageFileType::kUnknown: break;
  }
  throw_for_file(name, "not a PNG or JPEG image ({} bytes, unknown signature)", bytes.size());
}

void read_file_bytes(const std::filesystem::path& path, Bytes& out) { read_file_bytes(path.c_str(), out); }

void read_file_bytes(const char* path, Bytes& out) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_for_file<IoError>(path, "cannot open for reading: {}", std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw_for_file<IoError>(path, "not a readable regular file");
  }
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : 0;
      ::close(fd);
      throw_for_file<IoError>(path, "read failed after {} of {} bytes{}{}", done, out.size(),
                              err ? ": " : "", err ? std::strerror(err) : "");
    }
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
}

void read_png_u16(const std::filesystem::path& path, ImageU16& out) {
  Bytes bytes;
  read_file_bytes(path, bytes);
  decode_png_u16(bytes, out, path.string());
}

void read_color_image(const std::filesystem::path& path, ImageRgb8& out) {
  Bytes bytes;
  read_file_bytes(path, bytes);
  decode_color(bytes, out, path.string());
}

void write_png_u16(const std::filesystem::path& path, const ImageU16& image,
                   const PngEncodeOptions& options) {
  Bytes bytes;
  encode_png_u16(image, bytes, options);
  write_bytes(path, bytes);
}

void write_png_u8(const std::filesystem::path& path, const ImageU8& image, const PngEncodeOptions& options) {
  Bytes bytes;
  encode_png_u8(image, bytes, options);
  write_bytes(path, bytes);
}

void write_png_rgb(const std::filesystem::path& path, const ImageRgb8& image,
                   const PngEncodeOptions& options) {
  Bytes bytes;
  encode_png_rgb(image, bytes, options);
  write_bytes(path, bytes);
}

void write_jpeg(const std::filesystem::path& path, const ImageRgb8& image,
                const JpegEncodeOptions& options) {
  Bytes bytes;
  encode_jpeg(image, bytes, options);
  write_bytes(path, bytes);
}

}  // namespace objscan::io
