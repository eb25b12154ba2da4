// Image codecs: PNG through libspng (https://libspng.org/docs/), JPEG through
// the libjpeg API of libjpeg-turbo (libjpeg.txt of the IJG distribution).
//
// Decoders read from a memory buffer into a caller's Image, reusing its
// allocation (Image::resize keeps the buffer when it fits). `name` is the
// file or zip entry the bytes came from: every error message starts with it.
// Corrupt or truncated data throws FormatError; nothing is decoded partially
// without an error (libjpeg's "premature end" warnings count as errors).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "objscan/core/image.h"

namespace objscan::io {

using Bytes = std::vector<std::uint8_t>;
using ByteSpan = std::span<const std::uint8_t>;

// What the first bytes of a buffer say it is (PNG / JPEG signatures).
enum class ImageFileType { kPng, kJpeg, kUnknown };
ImageFileType sniff_image_type(ByteSpan bytes);

// The header of a PNG: size, bits per sample, samples per pixel (1 grey,
// 2 grey + alpha, 3 RGB or palette, 4 RGBA) and whether it has a palette.
struct PngInfo {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int channels = 0;
  bool palette = false;
};
PngInfo read_png_info(ByteSpan bytes, const std::string& name);

// A 16-bit greyscale PNG (depth maps). Any other PNG type is a FormatError.
void decode_png_u16(ByteSpan bytes, ImageU16& out, const std::string& name);
// An 8-bit greyscale PNG (masks). Any other PNG type is a FormatError.
void decode_png_u8(ByteSpan bytes, ImageU8& out, const std::string& name);
// Any PNG (grey, grey + alpha, RGB, RGBA, palette; 1 to 16 bits) as 8-bit
// RGB: alpha is dropped, 16-bit samples are scaled to 8 bits.
void decode_png_rgb(ByteSpan bytes, ImageRgb8& out, const std::string& name);
// A baseline or progressive JPEG (greyscale or YCbCr) as 8-bit RGB.
void decode_jpeg_rgb(ByteSpan bytes, ImageRgb8& out, const std::string& name);
// A colour image in either format, chosen by the signature of the bytes.
void decode_color(ByteSpan bytes, ImageRgb8& out, const std::string& name);

struct PngEncodeOptions {
  int compression_level = 6;  // zlib level, 0 (store) to 9 (smallest); 6 = zlib's default
  bool adaptive_filter = true;  // per-row filter choice (smaller files); false = no filtering (faster)
  void check() const;
};

struct JpegEncodeOptions {
  int quality = 95;  // libjpeg quality, 1 to 100
  bool chroma_subsampling = true;  // 4:2:0 (the usual camera output) instead of 4:4:4
  void check() const;
};

// Encoders write the whole file into `out` (resized; its capacity is reused).
void encode_png_u16(const ImageU16& image, Bytes& out, const PngEncodeOptions& options = {});
void encode_png_u8(const ImageU8& image, Bytes& out, const PngEncodeOptions& options = {});
void encode_png_rgb(const ImageRgb8& image, Bytes& out, const PngEncodeOptions& options = {});
void encode_jpeg(const ImageRgb8& image, Bytes& out, const JpegEncodeOptions& options = {});

// Reads a whole file into `out`, reusing its capacity. Throws IoError naming the file.
void read_file_bytes(const std::filesystem::path& path, Bytes& out);
// The same for a C string path; allocates nothing but growth of `out`.
void read_file_bytes(const char* path, Bytes& out);

// File helpers: read and decode / encode and write (atomically, AtomicFile).
void read_png_u16(const std::filesystem::path& path, ImageU16& out);
void read_color_image(const std::filesystem::path& path, ImageRgb8& out);
void write_png_u16(const std::filesystem::path& path, const ImageU16& image,
                   const PngEncodeOptions& options = {});
void write_png_u8(const std::filesystem::path& path, const ImageU8& image, const PngEncodeOptions& options = {});
void write_png_rgb(const std::filesystem::path& path, const ImageRgb8& image,
                   const PngEncodeOptions& options = {});
void write_jpeg(const std::filesystem::path& path, const ImageRgb8& image,
                const JpegEncodeOptions& options = {});

}  // namespace objscan::io
