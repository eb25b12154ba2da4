#include "objscan/io/decompress.h"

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

}  // namespace

void zlib_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  out.resize(expected_size);
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw_for_file(name, "zlib: cannot start inflating");
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = static_cast<uInt>(in.size());
  zs.next_out = out.data();
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&zs, Z_FINISH);
  const std::size_t produced = zs.total_out;
  const bool more_output = (rc == Z_BUF_ERROR || rc == Z_OK) && zs.avail_out == 0;
  const std::string message = zs.msg ? zs.msg : zError(rc);
  inflateEnd(&zs);
  if (rc == Z_STREAM_END) {
    if (produced != expected_size) wrong_size(name, "zlib", produced, expected_size);
    return;
  }
  if (more_output) throw_for_file(name, "zlib data decompresses to more than the expected {} bytes", expected_size);
  throw_for_file(name, "corrupt or truncated zlib data ({})", message);
}

void bz2_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  require(expected_size < std::numeric_limits<unsigned>::max() && in.size() < std::numeric_limits<unsigned>::max(),
          "{}: bzip2 block over 4 GB", name);
  out.resize(expected_size + 1);  // one spare byte tells "too much" from "exactly right"
  unsigned produced = static_cast<unsigned>(out.size());
  const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &produced,
                                            const_cast<char*>(reinterpret_cast<const char*>(in.data())),
                                            static_cast<unsigned>(in.size()), 0, 0);
  if (rc == BZ_OUTBUFF_FULL)
    throw_for_file(name, "bzip2 data decompresses to more than the expected {} bytes", expected_size);
  if (rc != BZ_OK) throw_for_file(name, "corrupt or truncated bzip2 data (libbz2 error {})", rc);
  if (produced != expected_size) wrong_size(name, "bzip2", produced, expected_size);
  out.resize(expected_size);
}

void lz4_frame_decompress(ByteSpan in, std::size_t expected_size, Bytes& out, const std::string& name) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) throw_for_file(name, "lz4: no context");
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, LZ4F_freeDecompressionContext);
  out.resize(expected_size);
  std::size_t in_pos = 0, out_pos = 0, hint = 1;
  while (in_pos < in.size()) {
    std::size_t in_n = in.size() - in_pos, out_n = out.size() - out_pos;
    hint = LZ4F_decompress(ctx.get(), out.data() + out_pos, &out_n, in.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint)) throw_for_file(name, "corrupt lz4 data ({})", LZ4F_getErrorName(hint));
    in_pos += in_n;
    out_pos += out_n;
    if (hint == 0) break;  // the frame is complete
    if (in_n == 0 && out_n == 0)
      throw_for_file(name, "lz4 data decompresses to more than the expected {} bytes", expected_size);
  }
  if (hint != 0) throw_for_file(name, "truncated lz4 data (the frame does not end)");
  if (in_pos != in.size()) throw_for_file(name, "{} bytes after the end of the lz4 frame", in.size() - in_pos);
  if (out_pos != expected_size) wrong_size(name, "lz4", out_pos, expected_size);
}

}  // namespace objscan::io::detail
