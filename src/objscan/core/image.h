// Image<T>: an owning, row-major image with an explicit stride (in elements).
// Pixels are stored in one flat buffer; resize() keeps the allocation when the
// new size fits, so per-frame buffers are allocated once in the steady state.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace objscan {

// An 8-bit RGB pixel.
struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};

template <typename T>
class Image {
 public:
  using value_type = T;

  Image() = default;
  Image(int width, int height, T fill = T{}) { resize(width, height, fill); }

  // Sets the size (stride = width). Reuses the buffer when it is large enough;
  // the pixel values are then unspecified unless fill is used via resize_fill.
  void resize(int width, int height) {
    assert(width >= 0 && height >= 0);
    width_ = width;
    height_ = height;
    stride_ = width;
    data_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  }
  void resize(int width, int height, T fill) {
    resize(width, height);
    this->fill(fill);
  }
  void fill(T value) { std::fill(data_.begin(), data_.end(), value); }

  int width() const { return width_; }
  int height() const { return height_; }
  int stride() const { return stride_; }
  bool empty() const { return width_ == 0 || height_ == 0; }
  std::size_t size() const { return static_cast<std::size_t>(width_) * height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  T& operator()(int x, int y) {
    assert(contains(x, y));
    return data_[static_cast<std::size_t>(y) * stride_ + x];
  }
  const T& operator()(int x, int y) const {
    assert(contains(x, y));
    return data_[static_cast<std::size_t>(y) * stride_ + x];
  }
  T* row(int y) { return data_.data() + static_cast<std::size_t>(y) * stride_; }
  const T* row(int y) const { return data_.data() + static_cast<std::size_t>(y) * stride_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }

  friend bool operator==(const Image& a, const Image& b) {
    return a.width_ == b.width_ && a.height_ == b.height_ && a.data_ == b.data_;
  }

 private:
  int width_ = 0;
  int height_ = 0;
  int stride_ = 0;
  std::vector<T> data_;
};

using ImageF = Image<float>;
using ImageU16 = Image<std::uint16_t>;
using ImageU8 = Image<std::uint8_t>;
using ImageRgb8 = Image<Rgb8>;

// Calls run(x0, kRun) for runs of kRun that cover [0, n) (run(0, n) if n <
// kRun). The last run overlaps the one before, so run must write elements
// [x0, x0 + len) only, from inputs it does not write.
template <int kRun, typename Run>
inline void for_each_run(int n, Run&& run) {
  if (n < kRun) {
    run(0, n);
    return;
  }
  for (int x0 = 0; x0 < n; x0 += kRun) run(x0 + kRun <= n ? x0 : n - kRun, kRun);
}

// Calls fn(x) for every x in [0, n), in runs of kRun with a compile-time
// trip count: GCC's -O2 vectoriser (the very-cheap cost model) only takes
// loops that need no scalar epilogue, and a row's width is not known at
// compile time. As for_each_run, fn must write element x only, from inputs
// it does not write.
template <int kRun, typename Fn>
inline void for_each_in_runs(int n, Fn&& fn) {
  for_each_run<kRun>(n, [&](int x0, int len) {
    if (len < kRun) {
      for (int x = x0; x < x0 + len; ++x) fn(x);
      return;
    }
    for (int k = 0; k < kRun; ++k) fn(x0 + k);
  });
}

}  // namespace objscan
