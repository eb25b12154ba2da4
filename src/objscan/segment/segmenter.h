// The object's pixels in each frame of a handheld scan (a still camera; the
// object turned in the hands), without a GPU:
//   1. foreground: depth in front of the learned background (background.h);
//   2. hands by colour (skin.h): the model is trained on the admitted pixels
//      of the foreground regions that enter from the image border (the
//      arms), during the first training_frames frames;
//   3. geometry: the rest of the foreground split into regions connected in
//      the image and in depth (no jump larger than max(1 cm, 3% of z)
//      between neighbours); regions that reach the image border (an arm, a
//      sleeve) or are small are not the object;
//   4. followed from frame to frame: the regions overlapping the previous
//      object (dilated by follow_px) are the object; with no previous one,
//      the largest region;
//   5. the object's pixels within hand_margin_px of a hand pixel are dropped
//      (mixed colours and depths along the contact), and its outline eroded
//      by erode_px (flying pixels at depth edges).
// Deterministic; frames are segmented in order (step 4 and the training
// depend on the frames before).
#pragma once

#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "objscan/core/frame.h"
#include "objscan/core/image.h"
#include "objscan/segment/background.h"
#include "objscan/segment/skin.h"

namespace objscan::segment {

struct SegmentOptions {
  std::optional<Rgb8> glove;         // the hands wear gloves of this colour (else bare skin)
  double depth_max_m = 2.0;          // nearer than this only (the object is held near the camera)
  int training_frames = 10;          // frames whose arm pixels train the hand colour model
  double training_reach = 0.12;      // hand pixels within this share of the image width beyond the first met train it
  int border_px = 3;                 // a region this close to the image border enters from outside
  double min_region_share = 0.0008;  // regions smaller than this share of the image are noise
  int follow_px = 24;                // the previous object dilated by this many pixels (at 640 px wide)
  int hand_margin_px = 3;            // object pixels this close to a hand are dropped
  int erode_px = 1;                  // the object's outline eroded by this many pixels

  void check() const;
};

// What segment() found in one frame.
struct SegmentStats {
  std::size_t foreground = 0;  // pixels in front of the background
  std::size_t hand = 0;        // of those, hand-coloured
  std::size_t object = 0;      // in the object's mask
  int regions = 0;             // candidate regions (not at the border, not small)
  bool followed = false;       // the object overlapped the previous frame's
};

class Segmenter {
 public:
  Segmenter(BackgroundModel background, const SegmentOptions& options);

  // The frame's mask (kMaskObject, kMaskHand, kMaskOther: masks.h), the
  // frame's size. depth_m of the frame as read (0 = none).
  SegmentStats segment(const RgbdFrame& frame, ImageU8& mask);
  // Trains the hand colour model on one frame without segmenting it (the
  // scan's first frames, before the first segment(); counts towards
  // training_frames).
  void train(const RgbdFrame& frame);

  const BackgroundModel& background() const { return background_; }
  const HandColorModel& hand_colors() const { return hands_; }
  const SegmentOptions& options() const { return options_; }
  // Totals over the frames segmented so far, for the report.
  nlohmann::json summary() const;

 private:
  void find_foreground(const RgbdFrame& frame);
  void train_hand_colors(const RgbdFrame& frame);
  void pick_object(const RgbdFrame& frame, SegmentStats& stats);
  void finish_mask(ImageU8& mask, SegmentStats& stats);

  BackgroundModel background_;
  SegmentOptions options_;
  HandColorModel hands_;
  int frames_ = 0;
  ImageU8 fg_, hand_, near_hand_, object_, previous_, scratch_;
  Image<int> labels_, steps_;
  bool has_previous_ = false;
  std::size_t total_frames_ = 0, frames_with_object_ = 0, frames_followed_ = 0;
  double object_share_sum_ = 0.0, hand_share_sum_ = 0.0;
};

}  // namespace objscan::segment
