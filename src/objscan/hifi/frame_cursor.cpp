#include "objscan/hifi/frame_cursor.h"

#include <algorithm>

namespace objscan::hifi {

FrameCursor::FrameCursor(io::FrameSource& source, std::size_t max_frames)
    : source_(source), max_frames_(max_frames), stamped_(source.has_timestamps()) {}

bool FrameCursor::read_one() {
  while (!ended_) {
    if (max_frames_ > 0 && read_ >= max_frames_) {
      ended_ = true;
      break;
    }
    ScanFrame f;
    f.ordinal = read_;
    const io::FrameStatus st = source_.next(f.frame);
    if (st == io::FrameStatus::kEnd) {
      ended_ = true;
      break;
    }
    ++read_;
    if (st == io::FrameStatus::kBadFrame) {
      ++unreadable_;
      continue;
    }
    if (!stamped_) f.frame.timestamp_s = static_cast<double>(f.frame.index);
    window_.push_back(std::move(f));
    return true;
  }
  return false;
}

void FrameCursor::drop_before(std::size_t ordinal) {
  const auto keep = std::find_if(window_.begin(), window_.end(), [&](const ScanFrame& f) { return f.ordinal >= ordinal; });
  window_.erase(window_.begin(), keep);
  while (window_.empty() && read_ < ordinal && read_one())
    if (window_.back().ordinal < ordinal) window_.clear();
}

std::span<const ScanFrame> FrameCursor::fill(std::size_t count) {
  while (window_.size() < count && read_one()) {
  }
  return {window_.data(), std::min(count, window_.size())};
}

}  // namespace objscan::hifi
