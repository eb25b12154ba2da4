// libFuzzer target: PNG decoding (libspng) into the three image types objscan reads.
#include "fuzz_input.h"
#include "objscan/io/image_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  const io::ByteSpan bytes(data, size);
  ImageU16 depth;
  ImageU8 grey;
  ImageRgb8 color;
  fuzz::expect_typed_errors([&] { io::decode_png_u16(bytes, depth, "fuzz.png"); });
  fuzz::expect_typed_errors([&] { io::decode_png_u8(bytes, grey, "fuzz.png"); });
  return fuzz::expect_typed_errors([&] { io::decode_png_rgb(bytes, color, "fuzz.png"); });
}
