// eval's self-consistency: the frames fused at their poses, every k-th
// frame's depth measured against that surface.
#include "objscan/eval/consistency.h"

#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "pipeline/synth_source.h"

namespace objscan::eval {
namespace {

using pipeline::testing::SynthSource;

SynthSource source() {
  synth::PathOptions po;
  po.frames = 20;
  po.speed = 0.1;
  return SynthSource("tabletop", "orbit", po, synth::NoiseOptions::none());
}

// The ground truth with the second half of the frames moved up by `offset_m` (world z: off the floor too).
Trajectory with_jump(const Trajectory& t, double offset_m) {
  Trajectory out = t;
  for (std::size_t i = t.size() / 2; i < t.size(); ++i) out[i].world_from_camera.translation().z() += offset_m;
  return out;
}

TEST(Consistency, ExactPosesAgreeAndAJumpDoesNot) {
  SynthSource s = source();
  ConsistencyOptions o;
  o.every = 4;
  const Consistency good = measure_consistency(s, s.ground_truth(), o);
  EXPECT_EQ(good.frames_fused, 20u);
  EXPECT_EQ(good.frames_measured, 5u);
  EXPECT_GT(good.within, 0.97);
  EXPECT_LT(good.median_m, 0.002);
  const Consistency bad = measure_consistency(s, with_jump(s.ground_truth(), 0.03), o);
  EXPECT_LT(bad.within, good.within - 0.1);
  // Per frame: the frames on either side of the jump disagree alike, each less than before.
  ASSERT_EQ(bad.frames.size(), good.frames.size());
  for (std::size_t i = 0; i < bad.frames.size(); ++i) EXPECT_LT(bad.frames[i].within, good.frames[i].within + 1e-9);
}

TEST(Consistency, DecodingOnceGivesTheSameAnswer) {
  SynthSource s = source();
  ConsistencyOptions o;
  o.every = 4;
  const Trajectory t = with_jump(s.ground_truth(), 0.02);
  const Consistency twice = measure_consistency(s, t, o);
  o.decode_once = true;
  const Consistency once = measure_consistency(s, t, o);
  EXPECT_EQ(once.points, twice.points);
  EXPECT_DOUBLE_EQ(once.within, twice.within);
  EXPECT_DOUBLE_EQ(once.median_m, twice.median_m);
  ASSERT_EQ(once.frames.size(), twice.frames.size());
  for (std::size_t i = 0; i < once.frames.size(); ++i) EXPECT_EQ(once.frames[i].index, twice.frames[i].index);
}

TEST(Consistency, DepthNoiseWidensTheTolerance) {
  SynthSource s = source();
  ConsistencyOptions o;
  o.every = 4;
  const Trajectory t = with_jump(s.ground_truth(), 0.02);
  const Consistency plain = measure_consistency(s, t, o);
  // sigma = 0.01 z^2: at the scene's 1-1.5 m a tolerance of 3-7 cm, more than the 2 cm jump.
  o.noise_sigma_per_m = 0.01;
  const Consistency noisy = measure_consistency(s, t, o);
  EXPECT_GT(noisy.within, plain.within + 0.05);
  EXPECT_GT(noisy.within, 0.9);
  EXPECT_DOUBLE_EQ(noisy.median_m, plain.median_m);  // the distances themselves do not change
  o.noise_k = -1;
  EXPECT_THROW(o.check(), InvalidArgument);
}

}  // namespace
}  // namespace objscan::eval
