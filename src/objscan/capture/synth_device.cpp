// synth:SCENE: the synthetic renderer (synth/sequence.h) as a live camera.
#include <charconv>

#include <fmt/format.h>

#include "objscan/capture/device.h"
#include "objscan/capture/pacer.h"
#include "objscan/core/error.h"
#include "objscan/synth/path.h"
#include "objscan/synth/scenes.h"
#include "objscan/synth/sequence.h"

namespace objscan::capture::detail {

namespace {

constexpr double kFps = 30.0;

struct SynthSpec {
  std::string scene;
  std::string path;  // empty: the scene's own
  synth::PathOptions path_options;
  std::string noise = "carmine";
  std::uint64_t seed = 1;
};

template <typename T>
T parse_number(const std::string& spec, const std::string& key, const std::string& value) {
  T v{};
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  require(ec == std::errc() && end == value.data() + value.size(), "--device synth:{}: {}={} is not a number", spec,
          key, value);
  return v;
}

// "tabletop,path=orbit,frames=300,noise=none,seed=2,speed=1".
SynthSpec parse_spec(const std::string& spec) {
  SynthSpec s;
  std::size_t pos = spec.find(',');
  s.scene = spec.substr(0, pos);
  while (pos != std::string::npos) {
    const std::size_t next = spec.find(',', pos + 1);
    const std::string item = spec.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
    const std::size_t eq = item.find('=');
    require(eq != std::string::npos, "--device synth:{}: \"{}\" is not key=value", spec, item);
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "path")
      s.path = value;
    else if (key == "frames")
      s.path_options.frames = parse_number<std::size_t>(spec, key, value);
    else if (key == "noise")
      s.noise = value;
    else if (key == "seed")
      s.seed = parse_number<std::uint64_t>(spec, key, value);
    else if (key == "speed")
      s.path_options.speed = parse_number<double>(spec, key, value);
    else
      throw InvalidArgument(
          fmt::format("--device synth:{}: unknown key \"{}\" (path, frames, noise, seed, speed)", spec, key));
    pos = next;
  }
  require(s.noise == "carmine" || s.noise == "none", "--device synth:{}: noise must be carmine or none", spec);
  s.path_options.seed = s.seed;
  s.path_options.fps = kFps;
  return s;
}

// The path made for the scene: orbit for the table top scenes, else the
// scene's namesake.
std::string default_path(const std::string& scene) {
  for (const std::string& p : synth::path_names())
    if (synth::scene_for_path(p) == scene) return p;
  return scene.starts_with("object") ? "object" : "orbit";
}

class SynthDevice final : public Device {
 public:
  SynthDevice(const std::string& spec_text, const DeviceOptions& options) : pacer_(options.rate) {
    const SynthSpec s = parse_spec(spec_text);
    const std::string path = s.path.empty() ? default_path(s.scene) : s.path;
    const PinholeCamera camera = PinholeCamera::primesense();
    sequence_ = std::make_unique<synth::SequenceRenderer>(
        synth::make_scene(s.scene), synth::make_path(path, s.path_options), camera,
        s.noise == "none" ? synth::NoiseOptions::none() : synth::NoiseOptions::carmine(), synth::RenderOptions{},
        s.seed);
    info_.spec = "synth:" + spec_text;
    info_.kind = "synth";
    info_.name = fmt::format("synthetic {} along '{}' ({} frames a loop, noise {}, seed {})", s.scene, path,
                             s.path_options.frames, s.noise, s.seed);
    info_.camera = camera;
    info_.camera_origin = "synthetic PrimeSense Carmine";
    info_.fps = kFps;
    info_.lock_step = options.rate == 0.0;
  }

  const DeviceInfo& info() const override { return info_; }

  ReadStatus read(CapturedFrame& out, int /*timeout_ms*/) override {
    const std::int64_t i = next_++;
    sequence_->render(static_cast<std::size_t>(i) % sequence_->size(), frame_, scratch_);
    frame_.index = i;
    frame_.timestamp_s = static_cast<double>(i) / kFps;
    to_captured(frame_, out);
    pacer_.wait(frame_.timestamp_s);
    return ReadStatus::kOk;
  }

 private:
  DeviceInfo info_;
  std::unique_ptr<synth::SequenceRenderer> sequence_;
  RgbdFrame frame_;
  synth::RenderBuffers scratch_;
  Pacer pacer_;
  std::int64_t next_ = 0;
};

}  // namespace

std::unique_ptr<Device> open_synth(const std::string& spec, const DeviceOptions& options) {
  return std::make_unique<SynthDevice>(spec, options);
}

}  // namespace objscan::capture::detail
