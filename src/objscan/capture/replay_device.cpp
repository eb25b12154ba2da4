// replay:SCAN: a scan played as if a camera were recording it.
#include <cmath>

#include <fmt/format.h>

#include "objscan/capture/device.h"
#include "objscan/capture/pacer.h"
#include "objscan/core/error.h"
#include "objscan/io/frame_source.h"

namespace objscan::capture::detail {

namespace {

// A scan without capture times plays at this rate (the Carmine's).
constexpr double kAssumedFps = 30.0;

class ReplayDevice final : public Device {
 public:
  ReplayDevice(const std::string& scan, const DeviceOptions& options) : options_(options), pacer_(options.rate) {
    io::SourceOptions so;
    so.compute_intensity = false;
    so.load_ground_truth = false;
    source_ = io::open_frame_source(scan, so);
    info_.spec = "replay:" + scan;
    info_.kind = "replay";
    info_.name = fmt::format("replay of {} ({})", scan, source_->format_name());
    info_.camera = source_->camera();
    info_.camera_origin = source_->camera_origin();
    info_.color_registered = source_->color_registered();
    info_.lock_step = options.rate == 0.0;
    timed_ = source_->has_timestamps();
  }

  const DeviceInfo& info() const override { return info_; }

  ReadStatus read(CapturedFrame& out, int /*timeout_ms*/) override {
    for (;;) {
      const io::FrameStatus s = source_->next(frame_);
      if (s == io::FrameStatus::kOk) break;
      if (s == io::FrameStatus::kBadFrame) continue;  // a camera would not deliver it either
      if (!options_.loop || played_ == 0) return ReadStatus::kEnd;
      start_next_loop();
    }
    ++played_;
    if (!first_) first_ = Origin{frame_.index, frame_.timestamp_s};
    to_captured(frame_, out);
    // Frame numbers and times as recorded, shifted by a loop's length per loop.
    const double media_s = media_time();
    out.number = frame_.index + number_offset_;
    out.timestamp_us = std::llround(media_s * 1e6);
    last_number_ = out.number;
    last_media_s_ = media_s;
    pacer_.wait(media_s);
    return ReadStatus::kOk;
  }

 private:
  struct Origin {
    std::int64_t index;
    double time_s;
  };

  // Capture time of the current frame: the scan's (shifted per loop), or
  // its frame number at 30 Hz for a scan without times.
  double media_time() const {
    const double own = timed_ ? frame_.timestamp_s : static_cast<double>(frame_.index - first_->index) / kAssumedFps;
    return own + time_offset_s_;
  }

  void start_next_loop() {
    source_->reset();
    // The next loop's first frame follows the last one by one frame period.
    number_offset_ = last_number_ + 1 - first_->index;
    const double own_first = timed_ ? first_->time_s : 0.0;
    time_offset_s_ = last_media_s_ + 1.0 / kAssumedFps - own_first;
    played_ = 0;
  }

  DeviceOptions options_;
  DeviceInfo info_;
  std::unique_ptr<io::FrameSource> source_;
  RgbdFrame frame_;
  Pacer pacer_;
  bool timed_ = false;
  std::optional<Origin> first_;
  std::size_t played_ = 0;  // frames of this loop
  std::int64_t number_offset_ = 0, last_number_ = 0;
  double time_offset_s_ = 0.0, last_media_s_ = 0.0;
};

}  // namespace

std::unique_ptr<Device> open_replay(const std::string& scan, const DeviceOptions& options) {
  return std::make_unique<ReplayDevice>(scan, options);
}

}  // namespace objscan::capture::detail
