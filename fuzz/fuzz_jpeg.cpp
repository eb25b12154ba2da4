// libFuzzer target: JPEG decoding (libjpeg-turbo), and colour decoding by signature.
#include "fuzz_input.h"
#include "objscan/io/image_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  const io::ByteSpan bytes(data, size);
  ImageRgb8 color;
  fuzz::expect_typed_errors([&] { io::decode_jpeg_rgb(bytes, color, "fuzz.jpg"); });
  return fuzz::expect_typed_errors([&] { io::decode_color(bytes, color, "fuzz.jpg"); });
}
