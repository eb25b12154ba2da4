// libFuzzer target: intrinsics files, as Open3D JSON and as 3x3 K text.
#include "fuzz_input.h"
#include "objscan/io/intrinsics_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  fuzz::expect_typed_errors([&] { io::read_intrinsics(fuzz::write_input("fuzz.json", data, size)); });
  return fuzz::expect_typed_errors([&] { io::read_intrinsics(fuzz::write_input("fuzz.txt", data, size)); });
}
