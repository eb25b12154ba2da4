// libFuzzer target: PLY meshes and point clouds (ascii and binary), and the header alone.
#include "fuzz_input.h"
#include "objscan/io/ply.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  const auto path = fuzz::write_input("fuzz.ply", data, size);
  fuzz::expect_typed_errors([&] { io::read_ply_info(path); });
  fuzz::expect_typed_errors([&] { io::read_ply_point_cloud(path); });
  return fuzz::expect_typed_errors([&] { io::read_ply_mesh(path); });
}
