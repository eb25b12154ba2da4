// Helpers of the recording tests: the fixtures of
// tests/data/recordings/make_recordings.py and their formulas.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../frames/frames_testing.h"
#include "objscan/core/error.h"
#include "objscan/core/frame.h"
#include "objscan/io/frame_source.h"
#include "testing/testing.h"

namespace objscan::io::recordings {

inline std::filesystem::path recording(const std::string& name) {
  return objscan::testing::fixtures_dir() / "recordings" / name;
}

// make_recordings.py: depth_raw, colour, grey_level.
inline std::uint16_t depth_raw(int x, int y, int k) {
  return (x == 0 && y == 0) ? 0 : static_cast<std::uint16_t>(1000 + 10 * x + 100 * y + k);
}
inline Rgb8 raw_color(int x, int y, int k) {
  return {static_cast<std::uint8_t>(16 * x), static_cast<std::uint8_t>(20 * y), static_cast<std::uint8_t>(40 * k)};
}
inline std::uint8_t grey_level(int bx, int by, int k) {
  return static_cast<std::uint8_t>(40 + 30 * bx + 50 * by + 10 * k);
}

inline void expect_depth(const RgbdFrame& f, int k, int width, int height) {
  ASSERT_EQ(f.depth_m.width(), width);
  ASSERT_EQ(f.depth_m.height(), height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) ASSERT_NEAR(f.depth_m(x, y), depth_raw(x, y, k) / 1000.0, 1e-6) << x << "," << y;
}

// The fixtures' depth camera: 16x12, f = 20 px, principal point (7.5, 5.5), mm.
inline void expect_fixture_camera(const FrameSource& src) {
  const PinholeCamera& c = src.camera();
  EXPECT_EQ(c.width, 16);
  EXPECT_EQ(c.height, 12);
  EXPECT_DOUBLE_EQ(c.fx, 20.0);
  EXPECT_DOUBLE_EQ(c.fy, 20.0);
  EXPECT_DOUBLE_EQ(c.cx, 7.5);
  EXPECT_DOUBLE_EQ(c.cy, 5.5);
  EXPECT_DOUBLE_EQ(src.depth_scale_per_m(), 1000.0);
}

// Reads every frame with its status.
struct Read {
  std::vector<RgbdFrame> frames;
  std::vector<FrameStatus> status;
  std::vector<std::string> messages;
};
inline Read read_all(FrameSource& src) {
  Read r;
  RgbdFrame f;
  for (FrameStatus st; (st = src.next(f)) != FrameStatus::kEnd;) {
    r.frames.push_back(f);
    r.status.push_back(st);
    r.messages.push_back(src.message());
  }
  return r;
}

// Frame k of a reading: read, numbered k, at t0 + dt k, with the formula's depth.
inline void expect_frame(const Read& r, int k, double t0, double dt, int width, int height) {
  ASSERT_EQ(r.status[k], FrameStatus::kOk) << r.messages[k];
  EXPECT_EQ(r.frames[k].index, k);
  EXPECT_NEAR(r.frames[k].timestamp_s, t0 + dt * k, 1e-6);
  expect_depth(r.frames[k], k, width, height);
}

// A copy of a fixture in a fresh folder, changed by `edit`.
inline std::filesystem::path edited_copy(const std::string& name, const std::function<void(std::string&)>& edit) {
  std::ifstream in(recording(name), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  edit(bytes);
  const auto path = objscan::testing::make_temp_dir("recording_" + name) / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// error_of<E>(fn): frames_testing.h.
using testing_frames::error_of;

}  // namespace objscan::io::recordings
