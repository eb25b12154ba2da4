// PNG through libspng 0.7 (https://libspng.org/docs/decode/, /docs/encode/).
#include <spng.h>

#include <cstdlib>
#include <memory>

#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"

static_assert(sizeof(objscan::Rgb8) == 3 && alignof(objscan::Rgb8) == 1,
              "Rgb8 must be packed RGB so that codecs write into Image<Rgb8> directly");

namespace objscan::io {

namespace {

// Larger images than this are refused before any allocation (corrupt headers).
constexpr std::uint32_t kMaxSide = 16384;
// Largest chunk and total chunk cache accepted while decoding.
constexpr std::size_t kMaxChunkBytes = std::size_t{64} << 20;

struct SpngFree {
  void operator()(spng_ctx* ctx) const { spng_ctx_free(ctx); }
};
using SpngPtr = std::unique_ptr<spng_ctx, SpngFree>;

[[noreturn]] void fail(const std::string& name, const char* what, int err) {
  throw_for_file(name, "{}: {}", what, spng_strerror(err));
}

// A decoder context on `bytes` with limits set and the header read.
SpngPtr open_decoder(ByteSpan bytes, const std::string& name, spng_ihdr& ihdr) {
  SpngPtr ctx(spng_ctx_new(0));
  if (!ctx) throw std::bad_alloc();
  spng_set_image_limits(ctx.get(), kMaxSide, kMaxSide);
  spng_set_chunk_limits(ctx.get(), kMaxChunkBytes, kMaxChunkBytes);
  if (int e = spng_set_png_buffer(ctx.get(), bytes.data(), bytes.size())) fail(name, "not a PNG", e);
  if (int e = spng_get_ihdr(ctx.get(), &ihdr)) fail(name, "not a readable PNG", e);
  return ctx;
}

int channels_of(std::uint8_t color_type) {
  switch (color_type) {
    case SPNG_COLOR_TYPE_GRAYSCALE: return 1;
    case SPNG_COLOR_TYPE_GRAYSCALE_ALPHA: return 2;
    case SPNG_COLOR_TYPE_TRUECOLOR:
    case SPNG_COLOR_TYPE_INDEXED: return 3;
    default: return 4;
  }
}

std::string describe(const spng_ihdr& h) {
  static constexpr const char* kTypes[] = {"greyscale", "?", "RGB", "palette", "greyscale+alpha",
                                           "?",         "RGBA"};
  const char* type = h.color_type < 7 ? kTypes[h.color_type] : "?";
  return fmt::format("{}-bit {}", h.bit_depth, type);
}

// Refuses a header whose image the file is too small to hold, before the
// image is allocated: the pixel rows (filter bytes left out) are stored
// deflated, and deflate compresses at most 1032:1 (zlib's technical notes).
// A 30-byte file claiming 11280x12680 would otherwise cost 430 MB and seconds.
void check_size_fits(const spng_ihdr& h, std::size_t file_bytes, const std::string& name) {
  const int samples = h.color_type == SPNG_COLOR_TYPE_INDEXED ? 1 : channels_of(h.color_type);
  const std::uint64_t row_bytes = (std::uint64_t{h.width} * samples * h.bit_depth + 7) / 8;
  const std::uint64_t pixel_bytes = row_bytes * h.height;
  if (pixel_bytes > std::uint64_t{1032} * file_bytes)
    throw_for_file(name, "PNG header says {}x{} ({} bytes of pixels), more than its {} bytes can hold", h.width,
                   h.height, pixel_bytes, file_bytes);
}

// Decodes into `out` (resized to the PNG's size) in spng format `fmt`.
template <typename T>
void decode_into(spng_ctx* ctx, const spng_ihdr& ihdr, int fmt, Image<T>& out, const std::string& name,
                 std::size_t file_bytes) {
  check_size_fits(ihdr, file_bytes, name);
  std::size_t len = 0;
  if (int e = spng_decoded_image_size(ctx, fmt, &len)) fail(name, "cannot decode PNG", e);
  out.resize(static_cast<int>(ihdr.width), static_cast<int>(ihdr.height));
  if (len != out.size() * sizeof(T))
    throw_for_file(name, "PNG decodes to {} bytes, expected {}", len, out.size() * sizeof(T));
  if (int e = spng_decode_image(ctx, out.data(), len, fmt, 0)) fail(name, "corrupt PNG data", e);
}

// Encodes `rows` (width * height pixels of `channels` samples of `bit_depth`
// bits, host-endian) as a PNG of `color_type` into `out`.
void encode(const void* pixels, std::size_t len, int width, int height, std::uint8_t color_type,
            std::uint8_t bit_depth, Bytes& out, const PngEncodeOptions& options) {
  options.check();
  require(width > 0 && height > 0, "encode PNG: image is empty ({}x{})", width, height);
  SpngPtr ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw std::bad_alloc();
  spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL, options.compression_level);
  spng_set_option(ctx.get(), SPNG_FILTER_CHOICE,
                  options.adaptive_filter ? SPNG_FILTER_CHOICE_ALL : SPNG_FILTER_CHOICE_NONE);
  spng_ihdr ihdr{};
  ihdr.width = static_cast<std::uint32_t>(width);
  ihdr.height = static_cast<std::uint32_t>(height);
  ihdr.color_type = color_type;
  ihdr.bit_depth = bit_depth;
  if (int e = spng_set_ihdr(ctx.get(), &ihdr))
    throw InvalidArgument(fmt::format("encode PNG: {}", spng_strerror(e)));
  if (int e = spng_encode_image(ctx.get(), pixels, len, SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE))
    throw InvalidArgument(fmt::format("encode PNG: {}", spng_strerror(e)));
  std::size_t png_len = 0;
  int err = 0;
  void* png = spng_get_png_buffer(ctx.get(), &png_len, &err);
  if (!png) throw InvalidArgument(fmt::format("encode PNG: {}", spng_strerror(err)));
  const auto* p = static_cast<const std::uint8_t*>(png);
  out.assign(p, p + png_len);
  std::free(png);
}

}  // namespace

void PngEncodeOptions::check() const {
  require(compression_level >= 0 && compression_level <= 9,
          "PNG compression level {} is outside [0, 9]", compression_level);
}

PngInfo read_png_info(ByteSpan bytes, const std::string& name) {
  spng_ihdr ihdr{};
  open_decoder(bytes, name, ihdr);
  return {static_cast<int>(ihdr.width), static_cast<int>(ihdr.height), ihdr.bit_depth,
          channels_of(ihdr.color_type), ihdr.color_type == SPNG_COLOR_TYPE_INDEXED};
}

void decode_png_u16(ByteSpan bytes, ImageU16& out, const std::string& name) {
  spng_ihdr ihdr{};
  SpngPtr ctx = open_decoder(bytes, name, ihdr);
  if (ihdr.color_type != SPNG_COLOR_TYPE_GRAYSCALE || ihdr.bit_depth != 16)
    throw_for_file(name, "expected a 16-bit greyscale PNG, found {}", describe(ihdr));
  decode_into(ctx.get(), ihdr, SPNG_FMT_PNG, out, name, bytes.size());  // SPNG_FMT_PNG: host-endian samples
}

void decode_png_u8(ByteSpan bytes, ImageU8& out, const std::string& name) {
  spng_ihdr ihdr{};
  SpngPtr ctx = open_decoder(bytes, name, ihdr);
  if (ihdr.color_type != SPNG_COLOR_TYPE_GRAYSCALE || ihdr.bit_depth > 8)
    throw_for_file(name, "expected an 8-bit greyscale PNG, found {}", describe(ihdr));
  decode_into(ctx.get(), ihdr, SPNG_FMT_G8, out, name, bytes.size());
}

void decode_png_rgb(ByteSpan bytes, ImageRgb8& out, const std::string& name) {
  spng_ihdr ihdr{};
  SpngPtr ctx = open_decoder(bytes, name, ihdr);
  decode_into(ctx.get(), ihdr, SPNG_FMT_RGB8, out, name, bytes.size());
}

void encode_png_u16(const ImageU16& image, Bytes& out, const PngEncodeOptions& options) {
  encode(image.data(), image.size() * 2, image.width(), image.height(), SPNG_COLOR_TYPE_GRAYSCALE,
         16, out, options);
}

void encode_png_u8(const ImageU8& image, Bytes& out, const PngEncodeOptions& options) {
  encode(image.data(), image.size(), image.width(), image.height(), SPNG_COLOR_TYPE_GRAYSCALE, 8,
         out, options);
}

void encode_png_rgb(const ImageRgb8& image, Bytes& out, const PngEncodeOptions& options) {
  encode(image.data(), image.size() * 3, image.width(), image.height(), SPNG_COLOR_TYPE_TRUECOLOR,
         8, out, options);
}

}  // namespace objscan::io
