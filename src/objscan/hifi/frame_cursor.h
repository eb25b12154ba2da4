// Sequential reading of a scan with a window of frames kept in memory: the
// fragments stage reads each frame once, a fragment shares its first frame
// with the previous one, and the frames a fragment left over (after a loss)
// are handed to the next.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "objscan/hifi/fragment.h"
#include "objscan/io/frame_source.h"

namespace objscan::hifi {

class FrameCursor {
 public:
  // max_frames: read at most this many (0 = all).
  FrameCursor(io::FrameSource& source, std::size_t max_frames);

  // Forgets (or reads and discards) every frame before `ordinal`.
  void drop_before(std::size_t ordinal);
  // The window after reading until it holds `count` readable frames or the scan ends.
  std::span<const ScanFrame> fill(std::size_t count);
  // No frame is left to read (the window may still hold some).
  bool source_ended() const { return ended_; }
  std::size_t window_size() const { return window_.size(); }
  std::size_t frames_read() const { return read_; }
  std::size_t frames_unreadable() const { return unreadable_; }

 private:
  bool read_one();  // appends the next readable frame; false at the end

  io::FrameSource& source_;
  std::size_t max_frames_;
  std::vector<ScanFrame> window_;
  std::size_t read_ = 0, unreadable_ = 0;
  bool ended_ = false;
  bool stamped_;
};

}  // namespace objscan::hifi
