#include "objscan/pipeline/prefetch.h"

#include <chrono>
#include <utility>

namespace objscan::pipeline {

FramePrefetcher::FramePrefetcher(io::FrameSource& source, std::size_t max_frames, bool threaded, std::size_t depth,
                                 FrameFilter* filter)
    : source_(source), filter_(filter), max_frames_(max_frames), threaded_(threaded), slots_(depth < 1 ? 1 : depth) {
  if (threaded_) thread_ = std::thread([this] { reader_loop(); });
}

FramePrefetcher::~FramePrefetcher() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  freed_.notify_all();
  thread_.join();
}

FetchedFrame FramePrefetcher::read_one(RgbdFrame& frame) {
  FetchedFrame info;
  if (max_frames_ != 0 && read_ >= max_frames_) return info;  // kEnd
  const auto t0 = std::chrono::steady_clock::now();
  info.status = source_.next(frame);
  info.decode_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (info.status == io::FrameStatus::kBadFrame) info.message = source_.message();
  if (info.status == io::FrameStatus::kOk && filter_) {
    const auto t1 = std::chrono::steady_clock::now();
    filter_->apply(frame);
    info.filter_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  }
  if (info.status != io::FrameStatus::kEnd) ++read_;
  return info;
}

void FramePrefetcher::reader_loop() {
  for (;;) {
    std::size_t tail;
    {
      std::unique_lock lock(mutex_);
      freed_.wait(lock, [&] { return stop_ || count_ < slots_.size(); });
      if (stop_) return;
      tail = (head_ + count_) % slots_.size();
    }
    // Only this thread touches the free slot at `tail` until it is published.
    Slot& slot = slots_[tail];
    try {
      slot.info = read_one(slot.frame);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      done_ = true;
      filled_.notify_all();
      return;
    }
    {
      std::lock_guard lock(mutex_);
      ++count_;
      if (slot.info.status == io::FrameStatus::kEnd) done_ = true;
    }
    filled_.notify_all();
    if (slot.info.status == io::FrameStatus::kEnd) return;
  }
}

FetchedFrame FramePrefetcher::next(RgbdFrame& out) {
  if (!threaded_) return read_one(out);
  std::unique_lock lock(mutex_);
  filled_.wait(lock, [&] { return count_ > 0 || done_; });
  if (count_ == 0) {
    if (error_) std::rethrow_exception(error_);
    return {};  // kEnd already delivered
  }
  Slot& slot = slots_[head_];
  const FetchedFrame info = slot.info;
  if (info.status == io::FrameStatus::kEnd) return info;  // stays in its slot: later calls get kEnd again
  std::swap(out, slot.frame);
  head_ = (head_ + 1) % slots_.size();
  --count_;
  lock.unlock();
  freed_.notify_all();
  return info;
}

}  // namespace objscan::pipeline
