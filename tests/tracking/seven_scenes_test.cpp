// Real data: 7-Scenes redkitchen, 500 Kinect v1 frames with ground truth
// (skipped where ../shared/data is absent). The ATE is recorded and bounded
// by what the tracker achieves (see the issue 5 note, beside Open3D's).
#include <gtest/gtest.h>

#include "objscan/io/frame_source.h"
#include "testing/testing.h"
#include "tracking/tracking_testing.h"

namespace objscan::tracking {
namespace {

TEST(SevenScenes, RedKitchenIsTrackedWithBoundedAte) {
  OBJSCAN_REQUIRE_SHARED(dir, "7scenes-redkitchen");
  const auto src = io::open_frame_source(dir);
  // 7-Scenes holds the raw Kinect v1 images: colour is not registered to
  // depth (color_registration.h); register it with the nominal values.
  TrackerOptions options;
  options.preprocess.color_registration = ColorRegistration::kinect_v1();
  Tracker tracker(src->camera(), options);
  Trajectory gt;
  RgbdFrame frame;
  while (src->next(frame) == io::FrameStatus::kOk) {
    ASSERT_TRUE(frame.world_from_camera_gt);
    gt.push_back({frame.timestamp_s, frame.index, *frame.world_from_camera_gt});
    if (tracker.track(frame).state == TrackState::kLost) break;
  }
  ASSERT_FALSE(tracker.loss()) << "lost at " << tracker.loss()->frame_index << ": " << tracker.loss()->detail;
  EXPECT_EQ(tracker.trajectory().size(), gt.size());
  const double ate = testing::ate_rmse(gt, tracker.trajectory());
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  // Measured 34.0 mm on 2 threads (70.7 mm without the colour registration;
  // Open3D 0.16 on the same frames: 41.9 mm legacy hybrid, 38.2 mm tensor
  // frame-to-model). The bound leaves margin for other thread counts.
  EXPECT_LE(ate, 0.04);
}

}  // namespace
}  // namespace objscan::tracking
