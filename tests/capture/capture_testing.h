// Helpers of the capture tests: small synthetic scans, frames, the CLI under
// a virtual display.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "objscan/capture/frame.h"
#include "testing/testing.h"

namespace objscan::testing {

// A Redwood zip of `frames` frames of synth:tabletop along its orbit (30 Hz
// timestamps, numbered from 0), written by io::RedwoodWriter: the first 12
// frames of the orbit, again and again (rendering is the slow part).
std::filesystem::path write_synth_scan(const std::filesystem::path& dir, const std::string& name, int frames);

// Frame i mod 12 of synth:tabletop (Carmine noise, seed 1) as a camera gives
// it, numbered i at 30 Hz. Equal to frame i of synth:tabletop for i < 12.
capture::CapturedFrame synth_frame(int i);

// The command prefix that runs under a virtual display ("xvfb-run -a ..."),
// or why there is none (then tests skip, or fail under CI=true).
struct Display {
  std::string prefix;  // empty: no display
  std::string why_not;
};
Display virtual_display();

// The number of files named like "*.png" (not temporary) in a folder.
int count_files(const std::filesystem::path& dir, const std::string& extension);

}  // namespace objscan::testing

// Skips the test (fails under CI=true) when no virtual display can be made.
#define OBJSCAN_REQUIRE_DISPLAY(var)                                             \
  const ::objscan::testing::Display var = ::objscan::testing::virtual_display(); \
  if (var.prefix.empty()) {                                                      \
    if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true")     \
      FAIL() << "CI=true but no virtual display: " << var.why_not;               \
    GTEST_SKIP() << var.why_not;                                                 \
  }
