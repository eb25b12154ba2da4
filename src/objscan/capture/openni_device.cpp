// openni2[:URI] and oni:FILE: OpenNI2 cameras and recordings (io/oni_stream.h).
#include <fmt/format.h>

#include "objscan/capture/device.h"
#include "objscan/core/error.h"
#include "objscan/io/oni_stream.h"

namespace objscan::capture::detail {

namespace {

class OpenNiDevice final : public Device {
 public:
  OpenNiDevice(std::unique_ptr<io::OniStream> stream, std::string spec, std::string kind, bool lock_step)
      : stream_(std::move(stream)) {
    const io::OniStreamInfo& s = stream_->info();
    info_.spec = std::move(spec);
    info_.kind = std::move(kind);
    info_.name = s.is_file ? fmt::format("OpenNI2 playback of {}", s.uri) : fmt::format("{} {}", s.vendor, s.name);
    info_.serial = s.serial;
    info_.camera = s.camera;
    info_.camera_origin = s.camera_origin;
    info_.color_registered = s.color_registered;
    info_.fps = s.fps;
    info_.lock_step = lock_step;
  }

  const DeviceInfo& info() const override { return info_; }

  ReadStatus read(CapturedFrame& out, int timeout_ms) override {
    for (;;) {
      switch (stream_->read(pair_, timeout_ms)) {
        case io::OniRead::kEnd:
          return ReadStatus::kEnd;
        case io::OniRead::kTimeout:
          return ReadStatus::kTimeout;
        case io::OniRead::kOk:
          break;
      }
      // A depth frame without its colour frame is one the device dropped:
      // its number is missing from the recording.
      if (pair_.has_color) break;
    }
    std::swap(out.color, pair_.color);
    std::swap(out.depth_mm, pair_.depth_mm);
    out.number = pair_.frame;
    out.timestamp_us = pair_.timestamp_us;
    return ReadStatus::kOk;
  }

 private:
  std::unique_ptr<io::OniStream> stream_;
  io::OniPair pair_;
  DeviceInfo info_;
};

}  // namespace

std::unique_ptr<Device> open_openni_camera(const std::string& uri) {
  io::OniStreamOptions o;  // 640x480 at 30 Hz, registered, synced, not mirrored
  return std::make_unique<OpenNiDevice>(io::OniStream::open_camera(uri, o), uri.empty() ? "openni2" : "openni2:" + uri,
                                        "openni2", false);
}

std::unique_ptr<Device> open_oni_file(const std::string& file, const DeviceOptions& options) {
  io::OniStreamOptions o;
  o.playback_speed = options.rate == 0.0 ? -1.0 : options.rate;  // lock-step: OpenNI's manual mode
  return std::make_unique<OpenNiDevice>(io::OniStream::open_file(file, o), "oni:" + file, "oni", options.rate == 0.0);
}

}  // namespace objscan::capture::detail
