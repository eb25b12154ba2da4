// Pipelined input: a reader thread decodes the next frames (JPEG / PNG,
// the slowest part of reading a scan) while the tracker works on the
// current one. Frames come out in the source's order, so results do not
// depend on it; buffers circulate between the two threads (no allocation in
// the steady state).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/core/frame.h"
#include "objscan/io/frame_source.h"

namespace objscan::pipeline {

// Changes each decoded frame before tracking, in frame order, on the
// reader's thread (handheld scans: only the object's pixels keep their
// depth, pipeline/handheld.h).
class FrameFilter {
 public:
  virtual ~FrameFilter() = default;
  virtual void apply(RgbdFrame& frame) = 0;
  // What it did, for report.json.
  virtual nlohmann::json report() const = 0;
};

// One frame as the reader left it.
struct FetchedFrame {
  io::FrameStatus status = io::FrameStatus::kEnd;
  std::string message;  // FrameSource::message() for a bad frame
  double decode_ms = 0.0;  // time the reader spent in FrameSource::next
  double filter_ms = 0.0;  // time the reader spent in FrameFilter::apply
};

class FramePrefetcher {
 public:
  // Reads at most max_frames frames (0 = all) from `source`, `depth` frames
  // ahead on a thread of its own, or inline when threaded is false; each
  // good frame passed through `filter` where one is given.
  FramePrefetcher(io::FrameSource& source, std::size_t max_frames, bool threaded = true, std::size_t depth = 3,
                  FrameFilter* filter = nullptr);
  ~FramePrefetcher();
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  // The next frame: swapped into `out` (out's old buffers go back to the
  // reader). kEnd after the last one or max_frames. Rethrows what the
  // reader threw.
  FetchedFrame next(RgbdFrame& out);

 private:
  struct Slot {
    RgbdFrame frame;
    FetchedFrame info;
  };
  FetchedFrame read_one(RgbdFrame& frame);
  void reader_loop();

  io::FrameSource& source_;
  FrameFilter* filter_;
  std::size_t max_frames_;
  std::size_t read_ = 0;
  bool threaded_;
  std::vector<Slot> slots_;
  std::size_t head_ = 0, count_ = 0;  // ring: filled slots [head_, head_ + count_)
  bool stop_ = false, done_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable filled_, freed_;
  std::thread thread_;
};

}  // namespace objscan::pipeline
