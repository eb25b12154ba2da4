// Real data: 7-Scenes redkitchen, 500 Kinect v1 frames with ground truth
// (skipped where ../shared/data is absent). The ATE is recorded and bounded
// by what the tracker achieves (see the issue 5 and 19 notes, beside Open3D's).
#include <gtest/gtest.h>

#include "objscan/io/frame_source.h"
#include "testing/testing.h"
#include "tracking/tracking_testing.h"

namespace objscan::tracking {
namespace {

struct KitchenRun {
  Trajectory gt, est;
  std::optional<LossInfo> loss;
  std::size_t gaps = 0;
};

// Tracks every stride-th frame of the kitchen; 7-Scenes has no capture
// times, so the rate of its frame numbers is stated: 30 Hz.
KitchenRun track_kitchen(const std::filesystem::path& dir, int stride) {
  io::SourceOptions so;
  so.frames.stride = stride;
  const auto src = io::open_frame_source(dir, so);
  // 7-Scenes holds the raw Kinect v1 images: colour is not registered to
  // depth (color_registration.h); register it with the nominal values.
  TrackerOptions options;
  options.preprocess.color_registration = ColorRegistration::kinect_v1();
  options.frame_rate_hz = 30.0;
  Tracker tracker(src->camera(), options);
  KitchenRun run;
  RgbdFrame frame;
  while (src->next(frame) == io::FrameStatus::kOk) {
    EXPECT_TRUE(frame.world_from_camera_gt);
    run.gt.push_back({frame.timestamp_s, frame.index, *frame.world_from_camera_gt});
    if (tracker.track(frame).state == TrackState::kLost) break;
  }
  run.est = tracker.trajectory();
  run.loss = tracker.loss();
  run.gaps = tracker.gaps().size();
  return run;
}

TEST(SevenScenes, RedKitchenIsTrackedWithBoundedAte) {
  OBJSCAN_REQUIRE_SHARED(dir, "7scenes-redkitchen");
  const KitchenRun run = track_kitchen(dir, 1);
  ASSERT_FALSE(run.loss) << "lost at " << run.loss->frame_index << ": " << run.loss->detail;
  EXPECT_EQ(run.est.size(), run.gt.size());
  const double ate = testing::ate_rmse(run.gt, run.est);
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  // Measured 35.4 mm on 2 threads (70.7 mm without the colour registration;
  // Open3D 0.16 on the same frames: 41.9 mm legacy hybrid, 38.2 mm tensor
  // frame-to-model). The bound leaves margin for other thread counts.
  EXPECT_LE(ate, 0.04);
}

// A low-frame-rate recorder (issue 19): every 6th frame, 5 frames/s, 84
// frames, up to 4.8 degrees and 9.4 cm between them (median 1.7 degrees,
// 4.4 cm). Open3D's legacy odometry chained frame to frame drifts to 27 cm
// here (bench/robustness.py); measured 3.82 cm.
TEST(SevenScenes, RedKitchenAtASixthOfTheFrameRateIsTracked) {
  OBJSCAN_REQUIRE_SHARED(dir, "7scenes-redkitchen");
  const KitchenRun run = track_kitchen(dir, 6);
  ASSERT_FALSE(run.loss) << "lost at " << run.loss->frame_index << ": " << run.loss->detail;
  EXPECT_EQ(run.gaps, 0u);
  EXPECT_EQ(run.est.size(), run.gt.size());
  const double ate = testing::ate_rmse(run.gt, run.est);
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  EXPECT_LE(ate, 0.06);
}

}  // namespace
}  // namespace objscan::tracking
