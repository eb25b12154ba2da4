// libFuzzer target: pose graphs, as g2o text and as objscan's / Open3D's JSON.
#include "fuzz_input.h"
#include "objscan/posegraph/g2o_io.h"
#include "objscan/posegraph/pose_graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  fuzz::expect_typed_errors([&] { posegraph::read_g2o(fuzz::write_input("fuzz.g2o", data, size)); });
  return fuzz::expect_typed_errors([&] { posegraph::read_pose_graph(fuzz::write_input("fuzz.json", data, size)); });
}
