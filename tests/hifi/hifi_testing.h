// Shared set-up of the hifi tests: the half-resolution configuration of
// tests/pipeline, a closed orbit, and the options of a small hifi run.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "objscan/core/se3.h"
#include "objscan/hifi/reconstruct.h"
#include "objscan/pipeline/reconstruct.h"
#include "pipeline/synth_source.h"

namespace objscan::hifi::testing {

// The 640x480 tracker configuration one octave down (as tests/pipeline).
inline tracking::TrackerOptions half_resolution_tracker() {
  tracking::TrackerOptions t;
  odometry::OdometryOptions& od = t.odometry;
  od.num_levels = 3;
  od.iterations = {6, 8, 10};
  od.icp_finest_level = od.rgbd_finest_level = 0;
  t.model_scale = 1.0;
  t.tsdf.voxel_size_m = 0.01;
  return t;
}

// A per-step bias: 0.05 deg about the vertical-ish axis and 0.5 mm sideways,
// so that fast tracking drifts by centimetres over one loop.
inline Pose drift() {
  Vector6d xi;
  xi << 0.0, 0.0009, 0.0003, 0.0005, 0.0, 0.0;
  return se3_exp(xi);
}

// One loop around the tabletop that closes on itself.
inline synth::PathOptions closed_orbit(std::size_t frames) {
  synth::PathOptions p;
  p.frames = frames;
  p.speed = 1.0;
  return p;
}

// Small fragments and light registration settings, so that a run takes seconds.
inline HifiOptions small_hifi(const tracking::TrackerOptions& tracker) {
  HifiOptions o;
  o.tracker = tracker;
  o.fragment.frames_per_fragment = 30;
  o.fragment.keyframe_interval = 4;
  o.fragment.max_cloud_points = 30000;
  o.fragment.cloud_voxel_m = 0.02;
  o.scene.voxel_size = 0.03;
  o.scene.ransac_max_iterations = 20000;
  o.scene.refine_voxel_factors = {1.0, 0.5};
  o.scene.refine_iterations = {30, 14};
  o.version = "test";
  return o;
}

using pipeline::testing::BlankedSource;

}  // namespace objscan::hifi::testing
