// libFuzzer target: trajectories (TUM, Redwood/Open3D .log, auto-detected) and 4x4 pose files.
#include "fuzz_input.h"
#include "objscan/io/trajectory_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace objscan;
  const auto path = fuzz::write_input("fuzz.txt", data, size);
  fuzz::expect_typed_errors([&] { io::read_tum_trajectory(path); });
  fuzz::expect_typed_errors([&] { io::read_log_trajectory(path); });
  fuzz::expect_typed_errors([&] { io::read_matrix_pose(path); });
  return fuzz::expect_typed_errors([&] { io::read_trajectory(path); });
}
