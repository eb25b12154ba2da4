#include "objscan/capture/device.h"

#include <cmath>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/io/oni_stream.h"
#include "objscan/synth/scenes.h"

namespace objscan::capture {

namespace {

constexpr const char* kKinds =
    "openni2[:URI] (a camera), oni:FILE (an OpenNI2 recording), replay:SCAN (any scan objscan reads), "
    "synth:SCENE[,path=P,frames=N,noise=carmine|none,seed=S,speed=X] (a synthetic scene)";

}  // namespace

void DeviceOptions::check() const {
  require(std::isfinite(rate) && rate >= 0.0, "device rate {} must be 0 (lock-step) or positive", rate);
}

std::unique_ptr<Device> open_device(const std::string& spec, const DeviceOptions& options) {
  options.check();
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string rest = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
  if (kind == "openni2") return detail::open_openni_camera(rest);
  require(colon != std::string::npos && !rest.empty(), "--device {}: expected one of {}", spec, kKinds);
  if (kind == "oni") return detail::open_oni_file(rest, options);
  if (kind == "replay") return detail::open_replay(rest, options);
  if (kind == "synth") return detail::open_synth(rest, options);
  throw InvalidArgument(fmt::format("--device {}: unknown device kind \"{}\"; expected one of {}", spec, kind, kKinds));
}

std::vector<DeviceListEntry> list_devices() {
  std::vector<DeviceListEntry> out;
  if (!io::openni_available()) {
    out.push_back({"openni2", "cameras: not available, objscan was built without OpenNI2 (libopenni2-dev)"});
  } else {
    try {
      const auto cameras = io::list_openni_cameras();
      if (cameras.empty()) out.push_back({"openni2", "no OpenNI2 camera connected"});
      for (const io::OniDeviceEntry& c : cameras)
        out.push_back({"openni2:" + c.uri, fmt::format("{} {} (OpenNI2 camera)", c.vendor, c.name)});
    } catch (const Error& e) {
      out.push_back({"openni2", fmt::format("cameras: OpenNI2 did not start ({})", e.what())});
    }
  }
  out.push_back({"oni:FILE", "an OpenNI2 recording (.oni), played back by OpenNI2 at its recorded rate (--rate)"});
  out.push_back({"replay:SCAN", "any scan objscan reads, at its recorded rate (--rate; 0 = lock-step; --loop)"});
  std::string scenes;
  for (const std::string& s : synth::scene_names()) scenes += (scenes.empty() ? "" : ", ") + s;
  out.push_back({"synth:SCENE", fmt::format("a synthetic scene as a live camera at 30 Hz: {}", scenes)});
  return out;
}

}  // namespace objscan::capture
