#include "objscan/io/scan_summary.h"

#include <algorithm>
#include <cmath>

namespace objscan::io {

namespace {

// Valid depths in 1 mm bins (the last bin collects everything beyond).
class DepthHistogram {
 public:
  DepthHistogram() : bins_(kBins, 0) {}

  void add(const ImageF& depth_m) {
    for (int y = 0; y < depth_m.height(); ++y) {
      const float* d = depth_m.row(y);
      for (int x = 0; x < depth_m.width(); ++x) {
        if (!(d[x] > 0.0f) || !std::isfinite(d[x])) continue;
        const long mm = std::lround(static_cast<double>(d[x]) * 1000.0);
        ++bins_[static_cast<std::size_t>(std::min<long>(mm, kBins - 1))];
        min_ = std::min(min_, d[x]);
        max_ = std::max(max_, d[x]);
        ++valid_;
      }
    }
    pixels_ += depth_m.size();
  }

  DepthStats stats() const {
    DepthStats s;
    if (pixels_ > 0) s.valid_fraction = static_cast<double>(valid_) / static_cast<double>(pixels_);
    if (valid_ == 0) return s;
    s.min_m = min_;
    s.max_m = max_;
    s.p01_m = percentile(0.01);
    s.p50_m = percentile(0.50);
    s.p99_m = percentile(0.99);
    return s;
  }

 private:
  static constexpr long kBins = 65536;
  // The smallest bin value (m) at or below which a fraction q of the valid pixels lie.
  double percentile(double q) const {
    const auto target = static_cast<std::size_t>(std::ceil(q * static_cast<double>(valid_)));
    std::size_t seen = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen >= std::max<std::size_t>(target, 1)) return static_cast<double>(i) * 1e-3;
    }
    return static_cast<double>(kBins - 1) * 1e-3;
  }

  std::vector<std::size_t> bins_;
  std::size_t valid_ = 0, pixels_ = 0;
  float min_ = INFINITY, max_ = 0.0f;
};

// Frame numbers and timestamps, in reading order.
void note_order(ScanSummary& s, const RgbdFrame& f, std::size_t max_listed) {
  if (s.frames_read == 0) {
    s.first_index = f.index;
    s.first_timestamp_s = f.timestamp_s;
  } else {
    for (std::int64_t n = s.last_index + 1; s.missing_counted && n < f.index; ++n, ++s.missing_count)
      if (s.missing.size() < max_listed) s.missing.push_back(n);
    if (s.has_timestamps && !(f.timestamp_s > s.last_timestamp_s)) {
      ++s.out_of_order_count;
      if (s.out_of_order.size() < max_listed) s.out_of_order.push_back(f.index);
    }
  }
  s.last_index = f.index;
  s.last_timestamp_s = f.timestamp_s;
}

void fill_header(ScanSummary& s, const FrameSource& source) {
  s.format = std::string(source.format_name());
  s.path = source.path().string();
  s.camera = source.camera();
  s.camera_origin = source.camera_origin();
  s.depth_scale_per_m = source.depth_scale_per_m();
  s.frames_listed = source.frame_count();
  s.selection = source.selection();
  s.missing_counted = s.selection.stride == 1;
  s.has_timestamps = source.has_timestamps();
}

}  // namespace

void ScanSummaryOptions::check() const {}

ScanSummary summarize_scan(FrameSource& source, const ScanSummaryOptions& options, Progress* progress) {
  options.check();
  ScanSummary s;
  fill_header(s, source);
  DepthHistogram histogram;
  RgbdFrame frame;
  source.reset();
  for (FrameStatus st; (st = source.next(frame)) != FrameStatus::kEnd;) {
    note_order(s, frame, options.max_listed);
    ++s.frames_read;
    if (st == FrameStatus::kBadFrame) {
      ++s.frames_bad;
      if (s.bad_messages.size() < options.max_listed) s.bad_messages.push_back(source.message());
    } else {
      ++s.frames_ok;
      histogram.add(frame.depth_m);
      s.frames_with_ground_truth += frame.world_from_camera_gt.has_value();
    }
    if (progress) progress->update(s.frames_read);
    if (options.max_frames > 0 && s.frames_read >= options.max_frames) break;
  }
  if (progress) progress->finish();
  s.depth = histogram.stats();
  if (s.has_timestamps && s.frames_read > 1) {
    s.duration_s = s.last_timestamp_s - s.first_timestamp_s;
    if (s.duration_s > 0) s.rate_hz = static_cast<double>(s.frames_read - 1) / s.duration_s;
  }
  return s;
}

}  // namespace objscan::io
