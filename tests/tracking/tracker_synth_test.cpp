// The tracker on synthetic scans with exact ground truth (320x240, the
// 640x480 configuration one octave down: tracking_testing.h).
#include <random>

#include <gtest/gtest.h>

#include "objscan/tracking/tracker.h"
#include "tracking/tracking_testing.h"

namespace objscan::tracking {
namespace {

using odometry::Method;
using testing::ate_rmse;
using testing::half_resolution_options;
using testing::run_synth;

// The paper's stationary scan, at its speed per frame (one loop in 300
// frames at 30 Hz, ~1.2 deg per frame), over the first 120 frames (0.4 loop).
synth::PathOptions orbit_part(std::size_t frames = 120) {
  synth::PathOptions p;
  p.frames = frames;
  p.speed = static_cast<double>(frames) / 300.0;
  return p;
}

TEST(TrackerSynth, StationaryOrbitWithCarmineNoiseIsWithinOneCentimetre) {
  const testing::SynthRun run =
      run_synth("tabletop", "orbit", orbit_part(), synth::NoiseOptions::carmine(), half_resolution_options());
  ASSERT_FALSE(run.loss) << run.loss->detail;
  EXPECT_EQ(run.est.size(), run.frames);
  const double ate = ate_rmse(run.gt, run.est);
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  EXPECT_LE(ate, 0.01);
}

// Noise off, the whole loop (300 frames). With Open3D's 4 cm truncation the
// loop measured 4.3 mm: where the camera passes the chair, the band was
// wider than its legs and seat, mixing their two sides, and every objective
// drifted ~0.3 mm per frame there (frames 85-120). The tracker's 3 cm
// (tracker.h, default_model_options) removes that. At 640x480 with the
// default options, as the issue states it (the 320x240 configuration with
// 8 mm voxels measures 2.1 mm).
TEST(TrackerSynth, StationaryOrbitWithoutNoiseIsWithinTwoMillimetres) {
  const testing::SynthRun run =
      run_synth("tabletop", "orbit", orbit_part(300), synth::NoiseOptions::none(), TrackerOptions{}, 1, {}, 1.0);
  ASSERT_FALSE(run.loss) << run.loss->detail;
  const double ate = ate_rmse(run.gt, run.est);
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  EXPECT_LE(ate, 0.002);
}

TEST(TrackerSynth, SameInputGivesTheSameTrajectoryBitForBit) {
  const synth::PathOptions p = orbit_part(30);
  const testing::SynthRun a = run_synth("tabletop", "orbit", p, synth::NoiseOptions::carmine(), half_resolution_options());
  const testing::SynthRun b = run_synth("tabletop", "orbit", p, synth::NoiseOptions::carmine(), half_resolution_options());
  ASSERT_EQ(a.est.size(), b.est.size());
  for (std::size_t i = 0; i < a.est.size(); ++i)
    EXPECT_TRUE(a.est[i].world_from_camera.matrix() == b.est[i].world_from_camera.matrix()) << "frame " << i;
}

// Recovery (tracker.h): a few bad frames in the middle of the orbit (no
// depth, then scrambled depth) are rejected with their reason, the tracker
// recovers against the model of the last good pose, and the scan succeeds
// with a bounded error.
TEST(TrackerSynth, RecoversFromBlankedAndScrambledFramesInTheMiddle) {
  const synth::PathOptions p = orbit_part(60);
  const auto hook = [](std::size_t i, RgbdFrame& f, const synth::SequenceRenderer&) {
    if (i >= 30 && i < 33) f.depth_m.fill(0.0f);  // the sensor returned nothing
    if (i == 33) {  // the sensor returned garbage: depth scrambled over its range
      std::mt19937 rng(5);
      std::uniform_real_distribution<float> z(0.4f, 2.5f);
      for (int y = 0; y < f.depth_m.height(); ++y)
        for (int x = 0; x < f.depth_m.width(); ++x) f.depth_m(x, y) = z(rng);
    }
  };
  TrackerOptions o = half_resolution_options();
  o.recovery_frames = 5;
  const testing::SynthRun run = run_synth("tabletop", "orbit", p, synth::NoiseOptions::carmine(), o, 1, hook);
  ASSERT_FALSE(run.loss) << run.loss->detail;
  ASSERT_EQ(run.rejected, 4u) << ::testing::PrintToString(run.rejections);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(run.rejections[k], std::pair(std::int64_t(30 + k), LossReason::kNoDepth));
  EXPECT_EQ(run.rejections[3].first, 33);
  EXPECT_NE(run.rejections[3].second, LossReason::kNone);
  ASSERT_EQ(run.est.size(), run.frames - 4);
  for (const StampedPose& s : run.est) EXPECT_TRUE(s.index < 30 || s.index > 33) << s.index;
  const double ate = ate_rmse(run.gt, run.est);
  RecordProperty("ate_rmse_mm", std::to_string(1e3 * ate));
  EXPECT_LE(ate, 0.01);
}

// Honest failure: on the orbit whose speed grows until tracking must break,
// the tracker says lost no later than the frame where its estimate first
// strays 10 cm from the truth, and never accepts a frame beyond that.
TEST(TrackerSynth, FastPathIsReportedLostBeforeTheEstimateIsTenCentimetresOff) {
  synth::PathOptions p;
  p.frames = 300;  // the speed grows along the whole path; tracking stops at the loss
  const testing::SynthRun run =
      run_synth("tabletop", "fast", p, synth::NoiseOptions::carmine(), half_resolution_options());
  ASSERT_TRUE(run.loss) << "the fast path was tracked to the end";
  RecordProperty("lost_at", std::to_string(run.loss->frame_index));
  const auto off = testing::first_frame_off_by(run.gt, run.est, 0.10);
  if (off) {
    EXPECT_LE(run.loss->frame_index, *off) << "the estimate was 10 cm off at frame " << *off;
  }
  EXPECT_GT(run.loss->frame_index, 20);  // the slow start is tracked
}

}  // namespace
}  // namespace objscan::tracking
