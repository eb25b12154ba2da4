// Tracking that does not give up (issue 19): gaps of unusable frames are
// bridged and reported, a camera that jumps back to where it was is found
// again against the model, object scans at a low frame rate and without
// timestamps are tracked; never a frame fused at a wrong pose.
#include <random>

#include <gtest/gtest.h>

#include "objscan/tracking/tracker.h"
#include "tracking/tracking_testing.h"

namespace objscan::tracking {
namespace {

using testing::ate_rmse;
using testing::half_resolution_options;

// The scan a test feeds: frame k shows path pose source[k], numbered k at
// `fps` (no timestamps: 0, as a recorder without them writes).
struct Feed {
  std::vector<std::size_t> source;
  double fps = 30.0;
  bool timestamps = true;
  std::function<void(std::size_t k, RgbdFrame&)> corrupt;  // applied to frame k
};

struct FedRun {
  Trajectory truth;  // of every fed frame, by its number
  Trajectory est;
  std::vector<Gap> gaps;
  std::optional<LossInfo> loss;
  std::size_t accepted_off = 0;  // accepted frames more than 2 cm from the truth
};

FedRun run_feed(const std::string& scene, const std::string& path, const synth::PathOptions& p, const Feed& feed,
                TrackerOptions o) {
  const PinholeCamera camera = PinholeCamera::primesense().scaled(0.5);
  synth::SequenceRenderer renderer(synth::make_scene(scene), synth::make_path(path, p), camera,
                                   synth::NoiseOptions::carmine(), {}, 1);
  Tracker tracker(camera, o);
  FedRun run;
  RgbdFrame frame;
  synth::RenderBuffers scratch;
  for (std::size_t k = 0; k < feed.source.size(); ++k) {
    renderer.render(feed.source[k], frame, scratch);
    frame.index = static_cast<std::int64_t>(k);
    frame.timestamp_s = feed.timestamps ? static_cast<double>(k) / feed.fps : 0.0;
    if (feed.corrupt) feed.corrupt(k, frame);
    run.truth.push_back({frame.timestamp_s, frame.index, renderer.path()[feed.source[k]].world_from_camera});
    const FrameReport& r = tracker.track(frame);
    if (r.state == TrackState::kLost) break;
  }
  run.est = tracker.trajectory();
  run.gaps = tracker.gaps();
  run.loss = tracker.loss();
  // Accepted poses against the truth, in the first camera's frame.
  const Pose gt0_inv = run.truth.front().world_from_camera.inverse();
  for (const StampedPose& s : run.est) {
    const Pose truth = gt0_inv * run.truth[static_cast<std::size_t>(s.index)].world_from_camera;
    run.accepted_off += translation_distance(truth, s.world_from_camera) > 0.02;
  }
  return run;
}

// An object scan's pace: one loop around the object in 20 s (the tracker
// tests' orbit takes 10 s; the dataset's scans last 77 s on average).
synth::PathOptions slow_orbit(std::size_t frames) {
  synth::PathOptions p;
  p.frames = frames;
  p.speed = static_cast<double>(frames) / 600.0;
  return p;
}

std::vector<std::size_t> iota(std::size_t first, std::size_t last) {
  std::vector<std::size_t> v;
  for (std::size_t i = first; i <= last; ++i) v.push_back(i);
  return v;
}

void scramble(RgbdFrame& f, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> z(0.4f, 2.5f);
  for (int y = 0; y < f.depth_m.height(); ++y)
    for (int x = 0; x < f.depth_m.width(); ++x) {
      f.depth_m(x, y) = z(rng);
      f.color(x, y) = Rgb8{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng()),
                           static_cast<std::uint8_t>(rng())};
    }
  to_intensity(f.color, f.intensity);
}

// One second of garbage (scrambled depth and colour) while the camera moves
// on 18 degrees: rejected, then the model seen from where the motion
// predicts the camera is found again; the gap is reported, its frames are
// not in the trajectory, and nothing is accepted off the truth.
TEST(Recovery, AOneSecondGapOfGarbageFramesIsBridgedAndReported) {
  Feed feed;
  feed.source = iota(0, 179);
  feed.corrupt = [](std::size_t k, RgbdFrame& f) {
    if (k >= 100 && k < 130) scramble(f, static_cast<unsigned>(k));
  };
  const FedRun run = run_feed("tabletop", "orbit", slow_orbit(180), feed, half_resolution_options());
  ASSERT_FALSE(run.loss) << run.loss->detail;
  ASSERT_EQ(run.gaps.size(), 1u);
  EXPECT_EQ(run.gaps[0].first_index, 100);
  EXPECT_EQ(run.gaps[0].last_index, 129);
  EXPECT_EQ(run.gaps[0].frames, 30u);
  EXPECT_NEAR(run.gaps[0].seconds, 31.0 / 30.0, 1e-9);  // from the last good frame (99) to the first after (130)
  EXPECT_EQ(run.est.size(), 150u);
  for (const StampedPose& s : run.est) EXPECT_TRUE(s.index < 100 || s.index >= 130) << s.index;
  EXPECT_EQ(run.accepted_off, 0u);
  EXPECT_LE(ate_rmse(run.truth, run.est), 0.01);
}

// The camera jumps back 2.7 s along its path (frames 110.. show poses
// 30..): no motion model predicts that, the model seen from a keyframe pose
// near where it lands finds it; without relocalisation nothing after the
// jump is tracked.
TEST(Recovery, ACameraThatJumpsBackIsFoundAgainAtAKeyframe) {
  Feed feed;
  feed.source = iota(0, 109);
  for (std::size_t i = 30; i < 80; ++i) feed.source.push_back(i);
  const FedRun run = run_feed("tabletop", "orbit", slow_orbit(180), feed, half_resolution_options());
  ASSERT_FALSE(run.loss) << run.loss->detail;
  ASSERT_EQ(run.gaps.size(), 1u);
  EXPECT_TRUE(run.gaps[0].relocalised);
  EXPECT_EQ(run.gaps[0].first_index, 110);
  EXPECT_LE(run.gaps[0].frames, 15u);  // within half a second
  EXPECT_EQ(run.accepted_off, 0u);
  EXPECT_EQ(run.est.size(), feed.source.size() - run.gaps[0].frames);

  TrackerOptions no_search = half_resolution_options();
  no_search.relocalise = false;
  const FedRun stuck = run_feed("tabletop", "orbit", slow_orbit(180), feed, no_search);
  EXPECT_TRUE(stuck.gaps.empty());
  EXPECT_EQ(stuck.est.size(), 110u);  // nothing after the jump
  EXPECT_EQ(stuck.accepted_off, 0u);
}

// An object scan as a 5 Hz recorder without timestamps writes it (the
// aeroplane of issue 19: 2-5 degrees between frames; here 4.5): every frame
// tracked, within a centimetre; textured and textureless.
TEST(Recovery, AnObjectScanAtFiveFramesPerSecondWithoutTimestampsIsTracked) {
  synth::PathOptions p;
  p.frames = 480;  // one loop in 16 s at 30 Hz
  Feed feed;
  for (std::size_t i = 0; i < p.frames; i += 6) feed.source.push_back(i);
  feed.timestamps = false;
  for (const char* scene : {"object", "object-textureless"}) {
    const FedRun run = run_feed(scene, "object", p, feed, half_resolution_options());
    ASSERT_FALSE(run.loss) << scene << ": " << run.loss->detail;
    EXPECT_EQ(run.est.size(), feed.source.size()) << scene;
    EXPECT_TRUE(run.gaps.empty()) << scene;
    const double ate = ate_rmse(run.truth, run.est);
    RecordProperty(std::string(scene) + "_ate_mm", std::to_string(1e3 * ate));
    EXPECT_LE(ate, 0.01) << scene;
  }
}

}  // namespace
}  // namespace objscan::tracking
