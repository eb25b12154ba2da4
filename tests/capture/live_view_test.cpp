#include "objscan/capture/live_view.h"

#include "capture_testing.h"
#include "objscan/capture/live_tracker.h"
#include "objscan/core/error.h"

namespace objscan::capture {
namespace {

TEST(LiveView, EachRangeHasItsOwnColour) {
  const DepthThresholds t = thresholds(LiveViewOptions{});
  EXPECT_EQ(t.far_mm, 2000);
  EXPECT_EQ(t.near_mm, 400);
  const Rgb8 grey{100, 100, 100};
  // In range: the camera's colour, untouched, up to 2 m inclusive.
  EXPECT_EQ(code_pixel(grey, 400, t), grey);
  EXPECT_EQ(code_pixel(grey, 2000, t), grey);
  // Beyond 2 m: red, (100 * 106 + 255 * 150 + 128) / 256 = 191 and (100 * 106 + 128) / 256 = 41.
  EXPECT_EQ(code_pixel(grey, 2001, t), (Rgb8{191, 41, 41}));
  EXPECT_EQ(code_pixel(grey, 60000, t), (Rgb8{191, 41, 41}));
  // Nearer than the sensor's minimum: yellow; no depth: blue-grey.
  EXPECT_EQ(code_pixel(grey, 399, t), (Rgb8{191, 170, 41}));
  EXPECT_EQ(code_pixel(grey, 0, t), (Rgb8{82, 88, 106}));
  EXPECT_EQ(classify(0, t), DepthClass::kNoDepth);
  EXPECT_EQ(classify(2001, t), DepthClass::kFar);
}

TEST(LiveView, TheFarDistanceIsAnOption) {
  LiveViewOptions o;
  o.far_m = 1.5;
  const DepthThresholds t = thresholds(o);
  EXPECT_EQ(classify(1501, t), DepthClass::kFar);
  EXPECT_EQ(classify(1500, t), DepthClass::kInRange);
  o.far_m = 0.3;
  EXPECT_THROW(o.check(), InvalidArgument);
}

TEST(LiveView, TheViewIsTheCodeOfEveryPixel) {
  const CapturedFrame f = testing::synth_frame(5);
  ImageRgb8 view;
  render_live_view(f, LiveViewOptions{}, view);
  const DepthThresholds t = thresholds(LiveViewOptions{});
  int far = 0, in_range = 0;
  for (int y = 0; y < f.depth_mm.height(); ++y)
    for (int x = 0; x < f.depth_mm.width(); ++x) {
      ASSERT_EQ(view(x, y), code_pixel(f.color(x, y), f.depth_mm(x, y), t));
      far += f.depth_mm(x, y) > 2000;
      in_range += classify(f.depth_mm(x, y), t) == DepthClass::kInRange;
    }
  EXPECT_GT(far, 1000);  // the floor and beyond
  EXPECT_GT(in_range, 1000);
}

TEST(LiveView, TheCentreDistanceIsTheMedianOfTheCentreRegion) {
  ImageU16 d(100, 100, 0);
  for (int y = 45; y < 55; ++y)
    for (int x = 45; x < 55; ++x) d(x, y) = static_cast<std::uint16_t>(1000 + (x - 45));  // 1000..1009 mm
  const CentreDistance c = centre_distance(d, 0.1);
  ASSERT_TRUE(c.median_m);
  EXPECT_NEAR(*c.median_m, 1.005, 1e-9);
  EXPECT_DOUBLE_EQ(c.valid_fraction, 1.0);
  EXPECT_FALSE(centre_distance(ImageU16(100, 100, 0)).median_m);
}

TEST(LiveView, TheOperatorIsToldTooCloseAndTooFar) {
  LiveTrackState t;
  CentreDistance c;
  c.median_m = 0.3;
  EXPECT_EQ(operator_message(t, c, LiveViewOptions{}), "too close");
  c.median_m = 2.5;
  EXPECT_EQ(operator_message(t, c, LiveViewOptions{}), "too far");
  c.median_m = 1.0;
  EXPECT_EQ(operator_message(t, c, LiveViewOptions{}), "");
  t.message = "tracking lost: go back to where it was";
  EXPECT_EQ(operator_message(t, c, LiveViewOptions{}), t.message);  // the tracker's message comes first
}

}  // namespace
}  // namespace objscan::capture
