#include "objscan/segment/mode.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "objscan/core/error.h"

namespace objscan::segment {

namespace {

// Share of the sampled pixels seen by both frames whose depths agree, and
// the share of pixels both see.
struct PairMeasure {
  double static_share = 0.0, valid_share = 0.0;
};

PairMeasure compare(const ImageF& a, const ImageF& b, const ModeOptions& o) {
  const int step = std::max(1, static_cast<int>(std::lround(o.step_px * a.width() / 640.0)));
  std::size_t sampled = 0, both = 0, agree = 0;
  for (int y = 0; y < a.height(); y += step)
    for (int x = 0; x < a.width(); x += step) {
      ++sampled;
      const float za = a(x, y), zb = b(x, y);
      if (!(za > 0.0f) || !(zb > 0.0f)) continue;
      ++both;
      const double tol = std::max(o.agree_m, o.agree_ratio * std::min(za, zb));
      agree += std::abs(za - zb) < tol;
    }
  PairMeasure m;
  if (sampled) m.valid_share = static_cast<double>(both) / static_cast<double>(sampled);
  if (both) m.static_share = static_cast<double>(agree) / static_cast<double>(both);
  return m;
}

}  // namespace

const char* to_string(ScanMode mode) { return mode == ScanMode::kHandheld ? "handheld" : "stationary"; }

void ModeOptions::check() const {
  require(window_s > 0.0, "mode detection: window_s must be > 0 (got {})", window_s);
  require(pairs >= 1, "mode detection: pairs must be >= 1 (got {})", pairs);
  require(assumed_fps > 0.0, "mode detection: assumed_fps must be > 0 (got {})", assumed_fps);
  require(min_static_share > 0.0 && min_static_share < 1.0,
          "mode detection: min_static_share must be in (0, 1) (got {})", min_static_share);
  require(step_px >= 1, "mode detection: step_px must be >= 1 (got {})", step_px);
  require(min_span_s >= 0.0 && min_span_s <= window_s, "mode detection: min_span_s must be in [0, window_s] (got {})",
          min_span_s);
}

nlohmann::json ModeEvidence::to_json() const {
  return {{"mode", to_string(mode)},
          {"decided", decided},
          {"seconds", seconds},
          {"static_share", static_share},
          {"least_static_share", least_static_share},
          {"reason", reason}};
}

ModeEvidence detect_mode(io::FrameSource& source, const ModeOptions& o) {
  o.check();
  ModeEvidence e;
  RgbdFrame first, frame;
  source.reset();
  io::FrameStatus st;
  while ((st = source.next(first)) == io::FrameStatus::kBadFrame) {
  }
  if (st != io::FrameStatus::kOk) {
    source.reset();
    e.reason = "no readable frame: stationary by default";
    return e;
  }
  const bool stamped = source.has_timestamps();
  const auto count = source.frame_count();
  const auto seconds_of = [&](const RgbdFrame& f) {
    return stamped ? f.timestamp_s - first.timestamp_s : static_cast<double>(f.index - first.index) / o.assumed_fps;
  };
  // Seconds per position: from the first two frames' times, or the assumed
  // rate; 0 (unknown) reads on frame by frame.
  double step_s = stamped ? 0.0 : 1.0 / o.assumed_fps;
  if (stamped && count && source.next(frame) == io::FrameStatus::kOk && seconds_of(frame) > 0.0)
    step_s = seconds_of(frame);
  double least = 1.0;
  for (int k = 1; k <= o.pairs; ++k) {
    const double target_s = o.window_s * k / o.pairs;
    if (step_s > 0.0 && count) {  // jump to the frame at about that time
      const auto pos = static_cast<std::size_t>(std::lround(target_s / step_s));
      if (pos >= *count) break;
      source.seek(pos);
      if (source.next(frame) != io::FrameStatus::kOk) continue;
    } else {
      bool found = false;
      while ((st = source.next(frame)) != io::FrameStatus::kEnd)
        if (st == io::FrameStatus::kOk && seconds_of(frame) >= target_s) {
          found = true;
          break;
        }
      if (!found) break;
    }
    const PairMeasure m = compare(first.depth_m, frame.depth_m, o);
    if (m.valid_share < o.min_valid_share) continue;
    e.seconds.push_back(seconds_of(frame));
    e.static_share.push_back(m.static_share);
    least = std::min(least, m.static_share);
  }
  source.reset();
  e.decided = !e.static_share.empty();
  if (!e.decided) {
    e.reason = "too few frames with depth in the first seconds: stationary by default";
    return e;
  }
  e.least_static_share = least;
  if (e.seconds.back() < o.min_span_s) {
    e.decided = false;
    e.reason = fmt::format("only {:.1f} s to compare (< {:.1f} s): stationary by default", e.seconds.back(), o.min_span_s);
    return e;
  }
  e.mode = least >= o.min_static_share ? ScanMode::kHandheld : ScanMode::kStationary;
  e.reason = fmt::format("{:.0f}% of the pixels stay static over the first {:.1f} s ({} {:.0f}%): {}", 100.0 * least,
                         e.seconds.back(), e.mode == ScanMode::kHandheld ? ">=" : "<", 100.0 * o.min_static_share,
                         e.mode == ScanMode::kHandheld ? "a still camera, the object moves" : "the camera moves");
  return e;
}

}  // namespace objscan::segment
