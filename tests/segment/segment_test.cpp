// The segment layer: skin colour, background, regions, the object's mask
// against the synthetic handheld scans' true labels, and mode detection.
#include <gtest/gtest.h>

#include "objscan/segment/background.h"
#include "objscan/segment/masks.h"
#include "objscan/segment/mode.h"
#include "objscan/segment/regions.h"
#include "objscan/segment/segmenter.h"
#include "objscan/segment/skin.h"
#include "pipeline/synth_source.h"

namespace objscan::segment {
namespace {

using pipeline::testing::HandheldSource;
using pipeline::testing::SynthSource;

TEST(SkinLocus, AdmitsSkinAndLeavesOutGreysBluesAndGreens) {
  EXPECT_TRUE(in_skin_locus(*chroma_of({204, 148, 120})));   // light skin
  EXPECT_TRUE(in_skin_locus(*chroma_of({120, 80, 60})));     // darker skin
  EXPECT_FALSE(in_skin_locus(*chroma_of({200, 200, 200})));  // grey
  EXPECT_FALSE(in_skin_locus(*chroma_of({120, 135, 200})));  // light blue (a sleeve)
  EXPECT_FALSE(in_skin_locus(*chroma_of({40, 160, 60})));    // green
  EXPECT_FALSE(chroma_of({10, 10, 10}).has_value());         // too dark to say
}

// The chromaticities of handheld-cup-realsense: the hand (r 0.40, g 0.34)
// and the washed-out red mug (r 0.43, g 0.31) are both in the locus.
TEST(HandColorModel, TrainedModelKeepsTheHandsColourAndDropsANearbyRed) {
  HandColorModel m = HandColorModel::skin();
  const Rgb8 hand{130, 112, 84}, mug{140, 101, 85};
  ASSERT_TRUE(m.admits(mug));  // the locus alone takes the mug for skin
  for (int i = 0; i < 3000; ++i)
    m.train({static_cast<std::uint8_t>(128 + i % 5), static_cast<std::uint8_t>(110 + i % 4),
             static_cast<std::uint8_t>(83 + i % 3)});
  m.finish_training();
  ASSERT_TRUE(m.trained());
  EXPECT_TRUE(m.is_hand(hand));
  EXPECT_TRUE(m.is_hand({65, 56, 42}));  // the same skin in shadow: chromaticity ignores brightness
  EXPECT_FALSE(m.is_hand(mug));
}

TEST(HandColorModel, GloveModeTakesTheGlovesColourOnly) {
  const HandColorModel m = HandColorModel::glove({40, 80, 200});
  EXPECT_TRUE(m.is_hand({40, 80, 200}));
  EXPECT_TRUE(m.is_hand({20, 40, 100}));
  EXPECT_FALSE(m.is_hand({204, 148, 120}));
}

TEST(Background, SecondFarthestDepthIsTheBackgroundAndMarginsGrowWithNoise) {
  BackgroundModel bg(2, 1, {});
  ImageF d(2, 1, 0.0f);
  for (const float z : {1.0f, 2.0f, 1.2f, 9.0f}) {  // 9 m once: an outlier
    d(0, 0) = z;
    bg.add(d);
  }
  EXPECT_FLOAT_EQ(bg.depth(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(bg.depth(1, 0), 0.0f);  // never seen
  EXPECT_TRUE(bg.in_front(0, 0, 1.9f));
  EXPECT_FALSE(bg.in_front(0, 0, 1.99f));  // within the margin
  EXPECT_TRUE(bg.in_front(1, 0, 5.0f));    // no background: anything is in front
  EXPECT_DOUBLE_EQ(bg.coverage(), 0.5);
}

TEST(Regions, DepthJumpsSplitRegionsAndBorderRegionsAreMarked) {
  ImageU8 m(6, 4, 0);
  ImageF d(6, 4, 1.0f);
  for (int y = 1; y < 3; ++y)
    for (int x = 1; x < 6; ++x) m(x, y) = 1;
  for (int y = 0; y < 4; ++y) d(4, y) = d(5, y) = 1.5f;  // a jump of 50 cm at x = 4
  Image<int> labels;
  const std::vector<Region> r = label_regions(m, d, 0.01, 0.03, 1, labels);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].pixels, 6u);
  EXPECT_FALSE(r[0].at_border);
  EXPECT_TRUE(r[1].at_border);  // reaches x = 5
  EXPECT_EQ(labels(0, 0), -1);
  ImageU8 grown, shrunk;
  dilate(m, 1, grown);
  EXPECT_EQ(grown(0, 0), 1);
  erode(m, 1, shrunk);
  EXPECT_EQ(shrunk(2, 1), 0);
}

// Precision and recall of the object's mask over a handheld scan against
// the true labels, on the pixels with depth (the sensor model leaves holes
// at depth edges), after the first ten frames.
struct Scores {
  double precision = 0.0, recall = 0.0, hand_as_object = 0.0;
};
Scores segment_scan(const std::string& object, std::uint64_t seed) {
  synth::HandheldOptions o;
  o.frames = 180;  // 6 s: the object moves off every background pixel at some time
  o.seed = seed;
  HandheldSource source(object, o);
  Segmenter seg(learn_background(source, {}), {});
  RgbdFrame frame;
  ImageU8 mask, truth;
  MaskScore total;
  for (int i = 0; source.next(frame) == io::FrameStatus::kOk; ++i) {
    seg.segment(frame, mask);
    truth.resize(mask.width(), mask.height());
    for (int y = 0; y < mask.height(); ++y)
      for (int x = 0; x < mask.width(); ++x) {
        const auto l = static_cast<synth::PixelLabel>(source.labels()(x, y));
        truth(x, y) = l == synth::PixelLabel::kObject ? kMaskObject : l == synth::PixelLabel::kHand ? kMaskHand : 0;
        if (frame.depth_m(x, y) <= 0.0f && truth(x, y) == kMaskObject) truth(x, y) = 0;  // no depth: not findable
      }
    if (i < 10) continue;
    const MaskScore s = score_mask(mask, truth);
    total.true_object += s.true_object, total.found_object += s.found_object, total.both += s.both;
    total.hand_as_object += s.hand_as_object;
  }
  return {total.precision(), total.recall(),
          static_cast<double>(total.hand_as_object) / static_cast<double>(total.found_object)};
}

TEST(Segmenter, FindsTheSyntheticObjectsAndLeavesTheHandsOut) {
  for (const std::string& object : synth::handheld_object_names()) {
    const Scores s = segment_scan(object, 1);
    EXPECT_GT(s.precision, 0.97) << object;
    // The outline is eroded and pixels near the hands dropped by design: at
    // 320x240 a large share of a small object (mug 0.63, bottle 0.64, toy 0.57).
    EXPECT_GT(s.recall, 0.55) << object;
    EXPECT_LT(s.hand_as_object, 0.003) << object;
  }
}

TEST(ModeDetection, TellsAStillCameraFromAMovingOne) {
  synth::HandheldOptions h;
  h.frames = 130;
  HandheldSource handheld("mug", h);
  const ModeEvidence e = detect_mode(handheld);
  EXPECT_EQ(e.mode, ScanMode::kHandheld) << e.reason;
  EXPECT_GT(e.least_static_share, 0.7);
  synth::PathOptions p;
  p.frames = 130;
  SynthSource orbit("tabletop", "orbit", p);
  const ModeEvidence s = detect_mode(orbit);
  EXPECT_EQ(s.mode, ScanMode::kStationary) << s.reason;
  EXPECT_LT(s.least_static_share, 0.3);
  RgbdFrame f;
  EXPECT_EQ(orbit.next(f), io::FrameStatus::kOk);  // reset to the first frame
  EXPECT_EQ(f.index, 0);
}

}  // namespace
}  // namespace objscan::segment
