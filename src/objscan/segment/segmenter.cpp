#include "objscan/segment/segmenter.h"

#include <algorithm>
#include <cmath>

#include "objscan/core/error.h"
#include "objscan/segment/masks.h"
#include "objscan/segment/regions.h"

namespace objscan::segment {

namespace {

constexpr double kJumpMinM = 0.01;  // depth jumps that split regions (regions.h)
constexpr double kJumpRatio = 0.03;

// A length given at 640 pixels wide, at this image's width.
int scaled_px(int px, int width) { return std::max(px > 0 ? 1 : 0, static_cast<int>(std::lround(px * width / 640.0))); }

}  // namespace

void SegmentOptions::check() const {
  require(depth_max_m > 0.0, "segmentation: depth_max_m must be > 0 (got {})", depth_max_m);
  require(training_frames >= 0, "segmentation: training_frames must be >= 0 (got {})", training_frames);
  require(border_px >= 0 && follow_px >= 0 && hand_margin_px >= 0 && erode_px >= 0,
          "segmentation: pixel distances must be >= 0");
  require(min_region_share >= 0.0 && min_region_share < 0.5,
          "segmentation: min_region_share must be in [0, 0.5) (got {})", min_region_share);
}

Segmenter::Segmenter(BackgroundModel background, const SegmentOptions& options)
    : background_(std::move(background)),
      options_(options),
      hands_(options.glove ? HandColorModel::glove(*options.glove) : HandColorModel::skin()) {
  options_.check();
}

void Segmenter::find_foreground(const RgbdFrame& frame) {
  const int w = frame.depth_m.width(), h = frame.depth_m.height();
  require(
      w == background_.width() && h == background_.height() && frame.color.width() == w && frame.color.height() == h,
      "segmentation: frame {} is {}x{}, the background {}x{}", frame.index, w, h, background_.width(),
      background_.height());
  fg_.resize(w, h);
  hand_.resize(w, h);
  const float zmax = static_cast<float>(options_.depth_max_m);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = frame.depth_m(x, y);
      const bool f = z > 0.0f && z < zmax && background_.in_front(x, y, z);
      fg_(x, y) = f;
      hand_(x, y) = f && hands_.is_hand(frame.color(x, y));
    }
}

void Segmenter::train_hand_colors(const RgbdFrame& frame) {
  if (hands_.trained() || frames_ >= options_.training_frames) {
    hands_.finish_training();
    return;
  }
  // The arms enter from the border: walk the foreground in from it (4-
  // connected, no depth jumps); the first hand-coloured pixels met and
  // those up to a hand's length further are the hand (a sleeve may come
  // first, the held object after).
  const int w = fg_.width(), h = fg_.height();
  const int border = scaled_px(options_.border_px, w);
  const int reach = std::max(1, static_cast<int>(options_.training_reach * w));
  steps_.resize(w, h);
  steps_.fill(-1);
  std::vector<int> queue;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (fg_(x, y) && (x < border || y < border || x >= w - border || y >= h - border)) {
        steps_(x, y) = 0;
        queue.push_back(y * w + x);
      }
  int first_hand = -1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int x = queue[q] % w, y = queue[q] / w, d = steps_(x, y);
    if (first_hand >= 0 && d > first_hand + reach) break;
    if (hands_.admits(frame.color(x, y))) {
      if (first_hand < 0) first_hand = d;
      hands_.train(frame.color(x, y));
    }
    const float z = frame.depth_m(x, y);
    const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h || !fg_(nx[k], ny[k]) || steps_(nx[k], ny[k]) >= 0 ||
          !depth_connected(z, frame.depth_m(nx[k], ny[k]), kJumpMinM, kJumpRatio))
        continue;
      steps_(nx[k], ny[k]) = d + 1;
      queue.push_back(ny[k] * w + nx[k]);
    }
  }
  if (frames_ + 1 >= options_.training_frames) hands_.finish_training();
}

void Segmenter::pick_object(const RgbdFrame& frame, SegmentStats& stats) {
  const int w = fg_.width(), h = fg_.height();
  // Candidates: foreground, not near a hand (the mixed pixels along an
  // arm's outline would bridge the object to the border).
  dilate(hand_, scaled_px(options_.hand_margin_px, w), near_hand_);
  scratch_.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) scratch_(x, y) = fg_(x, y) && !near_hand_(x, y);
  const int border = scaled_px(options_.border_px, w);
  const std::vector<Region> regions = label_regions(scratch_, frame.depth_m, kJumpMinM, kJumpRatio, border, labels_);
  const auto min_pixels = static_cast<std::size_t>(options_.min_region_share * static_cast<double>(w) * h);
  std::vector<std::size_t> overlap(regions.size(), 0);
  if (has_previous_) {
    ImageU8 grown;
    dilate(previous_, scaled_px(options_.follow_px, w), grown);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (labels_(x, y) >= 0 && grown(x, y)) ++overlap[static_cast<std::size_t>(labels_(x, y))];
  }
  std::vector<std::uint8_t> keep(regions.size(), 0);
  int largest = -1;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].at_border || regions[i].pixels < min_pixels) continue;
    ++stats.regions;
    // Followed: a tenth of the region lies where the object was (a part
    // dropped in one frame comes back in the next).
    if (overlap[i] * 10 > regions[i].pixels) keep[i] = 1, stats.followed = true;
    if (largest < 0 || regions[i].pixels > regions[static_cast<std::size_t>(largest)].pixels)
      largest = static_cast<int>(i);
  }
  if (!stats.followed && largest >= 0) keep[static_cast<std::size_t>(largest)] = 1;
  object_.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = labels_(x, y);
      object_(x, y) = l >= 0 && keep[static_cast<std::size_t>(l)];
    }
}

void Segmenter::finish_mask(ImageU8& mask, SegmentStats& stats) {
  const int w = fg_.width(), h = fg_.height();
  ImageU8 eroded;
  erode(object_, scaled_px(options_.erode_px, w), eroded);
  mask.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t m = kMaskOther;
      if (hand_(x, y))
        m = kMaskHand;
      else if (eroded(x, y))
        m = kMaskObject;
      mask(x, y) = m;
      stats.foreground += fg_(x, y);
      stats.hand += hand_(x, y);
      stats.object += m == kMaskObject;
    }
  previous_ = object_;
  has_previous_ = stats.object > 0;
}

void Segmenter::train(const RgbdFrame& frame) {
  find_foreground(frame);
  train_hand_colors(frame);
  ++frames_;
}

SegmentStats Segmenter::segment(const RgbdFrame& frame, ImageU8& mask) {
  SegmentStats stats;
  find_foreground(frame);
  train_hand_colors(frame);
  pick_object(frame, stats);
  finish_mask(mask, stats);
  ++frames_;
  ++total_frames_;
  const double pixels = static_cast<double>(mask.size());
  frames_with_object_ += stats.object > 0;
  frames_followed_ += stats.followed;
  object_share_sum_ += static_cast<double>(stats.object) / pixels;
  hand_share_sum_ += static_cast<double>(stats.hand) / pixels;
  return stats;
}

nlohmann::json Segmenter::summary() const {
  const double n = std::max<double>(1.0, static_cast<double>(total_frames_));
  return {
      {"frames", total_frames_},
      {"frames_with_object", frames_with_object_},
      {"frames_followed", frames_followed_},
      {"mean_object_share", object_share_sum_ / n},
      {"mean_hand_share", hand_share_sum_ / n},
      {"background_frames", background_.frames()},
      {"background_coverage", background_.coverage()},
      {"hand_model", options_.glove ? "glove" : "skin"},
      {"hand_model_trained", hands_.trained()},
      {"hand_model_samples", hands_.samples()},
      {"hand_chroma", hands_.trained() ? nlohmann::json{hands_.mean().r, hands_.mean().g} : nlohmann::json(nullptr)}};
}

}  // namespace objscan::segment
