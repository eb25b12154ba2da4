// libFuzzer target: a sens scan file, opened and read (fuzz_scan.h).
#include "fuzz_scan.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return objscan::fuzz::read_scan("scan.sens", data, size, objscan::io::SourceFormat::kSens);
}
