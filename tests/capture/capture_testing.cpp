#include "capture_testing.h"

#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>

#include <unistd.h>

#include "objscan/io/redwood_writer.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"

namespace objscan::testing {

namespace fs = std::filesystem;

namespace {

// Rendering a 640x480 frame takes ~0.1 s here: tests render each of the
// first kDistinct frames once and reuse them.
constexpr int kDistinct = 12;

const RgbdFrame& rendered(int i) {
  static const synth::SequenceRenderer seq(synth::make_scene("tabletop"), synth::make_path("orbit", {}),
                                           PinholeCamera::primesense());
  static std::mutex mutex;
  static std::map<int, RgbdFrame> cache;
  std::lock_guard lock(mutex);
  auto it = cache.find(i % kDistinct);
  if (it == cache.end()) it = cache.emplace(i % kDistinct, seq.render(static_cast<std::size_t>(i % kDistinct))).first;
  return it->second;
}

}  // namespace

fs::path write_synth_scan(const fs::path& dir, const std::string& name, int frames) {
  const fs::path zip = dir / (name + ".zip");
  io::RedwoodWriter w(zip, PinholeCamera::primesense());
  for (int i = 0; i < frames; ++i) {
    RgbdFrame f = rendered(i);
    f.index = i;
    f.timestamp_s = i / 30.0;
    f.world_from_camera_gt.reset();
    w.add(f);
  }
  w.close();
  return zip;
}

capture::CapturedFrame synth_frame(int i) {
  capture::CapturedFrame f;
  capture::to_captured(rendered(i), f);
  f.number = i;
  f.timestamp_us = static_cast<std::int64_t>(i) * 33333;
  return f;
}

Display virtual_display() {
  Display d;
  // xvfb-run -a takes the first free display from -n on: tests running at
  // once (ctest -j) start from different numbers, so that two of them do not
  // race for the same one.
  const std::string xvfb = "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 800) + " -s '-screen 0 1280x1024x24' ";
  if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
    d.why_not = "xvfb-run is not installed (Debian package xvfb)";
    return d;
  }
  if (std::system((xvfb + "true >/dev/null 2>&1").c_str()) != 0) {
    d.why_not = "xvfb-run cannot start a virtual display here";
    return d;
  }
  d.prefix = xvfb;
  return d;
}

int count_files(const fs::path& dir, const std::string& extension) {
  int n = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == extension) ++n;
  return n;
}

}  // namespace objscan::testing
