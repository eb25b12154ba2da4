#include "objscan/io/decompress.h"

#include <algorithm>
#include <climits>
#include <limits>
#include <memory>

#include <bzlib.h>
#include <lz4frame.h>
#include <zlib.h>

#include "objscan/core/error.h"

namespace objscan::io::detail {

namespace {

[[noreturn]] void wrong_size(const std::string& name, const char* what, std::size_t got, std::size_t expected) {
  throw_for_file(name, "{} data decompresses to {} bytes, expected {}", what, got, expected);
}

// The output of a decompression that grows as data is produced, up to
// `limit` bytes: a size read from a corrupt header (a bag chunk says how
// large it decompresses, up to 4 GB) costs memory only for the data that is
// there. Starts at 16 times the input (at least 1 MiB), then doubles.
class OutputBuffer {
 public:
  OutputBuffer(Bytes& out, std::size_t limit, std::size_t in_size) : out_(out), limit_(limit) {
    out_.resize(std::min(limit_, std::max<std::size_t>(std::size_t{1} << 20, 16 * in_size)));
  }
  std::uint8_t* free_space() { return out_.data() + used_; }
  std::size_t free_bytes() const { return out_.size() - used_; }
  void produced(std::size_t n) { used_ += n; }
  std::size_t used() const { return used_; }
  // Makes room for more; false at the limit.
  bool grow() {
    if (out_.size() >= limit_) return false;
    out_.resize(std::min(limit_, 2 * out_.size()));
    return true;
  }

 private:
  Bytes& out_;
  std::size_t limit_;
  std::size_t used_ = 0;
};

}  // namespace

void zlib_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw_for_file(name, "zlib: cannot start inflating");
  const std::unique_ptr<z_stream, decltype(&inflateEnd)> end(&zs, inflateEnd);
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = static_cast<uInt>(in.size());
  OutputBuffer buffer(out, expected_size, in.size());
  for (;;) {
    zs.next_out = buffer.free_space();
    zs.avail_out = static_cast<uInt>(std::min<std::size_t>(buffer.free_bytes(), UINT_MAX));
    const uInt before = zs.avail_out;
    const int rc = inflate(&zs, Z_NO_FLUSH);
    buffer.produced(before - zs.avail_out);
    if (rc == Z_STREAM_END) break;
    const bool output_full = zs.avail_out == 0;
    if ((rc == Z_OK || rc == Z_BUF_ERROR) && output_full) {
      if (buffer.grow()) continue;
      throw_for_file(name, "zlib data decompresses to more than the expected {} bytes", expected_size);
    }
    throw_for_file(name, "corrupt or truncated zlib data ({})",
                   zs.msg ? zs.msg : zError(rc == Z_OK ? Z_BUF_ERROR : rc));
  }
  if (buffer.used() != expected_size) wrong_size(name, "zlib", buffer.used(), expected_size);
  out.resize(expected_size);
}

void bz2_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  require(in.size() < std::numeric_limits<unsigned>::max(), "{}: bzip2 block over 4 GB", name);
  bz_stream bs{};
  if (BZ2_bzDecompressInit(&bs, 0, 0) != BZ_OK) throw_for_file(name, "bzip2: cannot start decompressing");
  const std::unique_ptr<bz_stream, decltype(&BZ2_bzDecompressEnd)> end(&bs, BZ2_bzDecompressEnd);
  bs.next_in = const_cast<char*>(reinterpret_cast<const char*>(in.data()));
  bs.avail_in = static_cast<unsigned>(in.size());
  // One spare byte tells "too much" from "exactly right".
  OutputBuffer buffer(out, expected_size + 1, in.size());
  for (;;) {
    bs.next_out = reinterpret_cast<char*>(buffer.free_space());
    bs.avail_out = static_cast<unsigned>(std::min<std::size_t>(buffer.free_bytes(), UINT_MAX));
    const unsigned before = bs.avail_out;
    const int rc = BZ2_bzDecompress(&bs);
    buffer.produced(before - bs.avail_out);
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) throw_for_file(name, "corrupt or truncated bzip2 data (libbz2 error {})", rc);
    if (bs.avail_out > 0 && bs.avail_in == 0)
      throw_for_file(name, "corrupt or truncated bzip2 data (libbz2 error {})", BZ_UNEXPECTED_EOF);
    if (bs.avail_out == 0 && !buffer.grow())
      throw_for_file(name, "bzip2 data decompresses to more than the expected {} bytes", expected_size);
  }
  if (buffer.used() != expected_size) wrong_size(name, "bzip2", buffer.used(), expected_size);
  out.resize(expected_size);
}

void lz4_frame_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw_for_file(name, "lz4: no context");
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, LZ4F_freeDecompressionContext);
  OutputBuffer buffer(out, expected_size, in.size());
  std::size_t in_pos = 0, hint = 1;
  while (in_pos < in.size()) {
    std::size_t in_n = in.size() - in_pos, out_n = buffer.free_bytes();
    hint = LZ4F_decompress(ctx.get(), buffer.free_space(), &out_n, in.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint)) throw_for_file(name, "corrupt lz4 data ({})", LZ4F_getErrorName(hint));
    in_pos += in_n;
    buffer.produced(out_n);
    if (hint == 0) break;  // the frame is complete
    if (in_n == 0 && out_n == 0 && (buffer.free_bytes() > 0 || !buffer.grow()))
      throw_for_file(name, "lz4 data decompresses to more than the expected {} bytes", expected_size);
  }
  if (hint != 0) throw_for_file(name, "truncated lz4 data (the frame does not end)");
  if (in_pos != in.size()) throw_for_file(name, "{} bytes after the end of the lz4 frame", in.size() - in_pos);
  if (buffer.used() != expected_size) wrong_size(name, "lz4", buffer.used(), expected_size);
  out.resize(expected_size);
}

}  // namespace objscan::io::detail
