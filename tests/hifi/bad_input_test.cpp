// Bad input: one clear error, and no mesh.ply.
#include <filesystem>

#include <gtest/gtest.h>

#include "objscan/core/error.h"
#include "hifi/hifi_testing.h"
#include "testing/testing.h"

namespace objscan::hifi {
namespace {

namespace fs = std::filesystem;

// A scan without a single readable frame.
class BrokenSource : public io::FrameSource {
 public:
  explicit BrokenSource(std::size_t bad_frames) : bad_(bad_frames) {}
  std::string_view format_name() const override { return "broken"; }
  const fs::path& path() const override { return path_; }
  const PinholeCamera& camera() const override { return camera_; }
  const std::string& camera_origin() const override { return origin_; }
  double depth_scale_per_m() const override { return 1000.0; }
  std::optional<std::size_t> frame_count() const override { return bad_; }
  bool has_timestamps() const override { return false; }
  bool has_ground_truth() const override { return false; }
  io::FrameStatus next(RgbdFrame& frame) override {
    if (next_ >= bad_) return io::FrameStatus::kEnd;
    frame.index = static_cast<std::int64_t>(next_++);
    return io::FrameStatus::kBadFrame;
  }
  const std::string& message() const override { return message_; }
  void reset() override { next_ = 0; }

 private:
  std::size_t bad_, next_ = 0;
  fs::path path_ = "broken-scan";
  PinholeCamera camera_ = PinholeCamera::primesense().scaled(0.5);
  std::string origin_ = "test", message_ = "cannot decode";
};

TEST(HifiBadInput, AnEmptyScanIsOneErrorAndNoMesh) {
  for (std::size_t bad : {0u, 3u}) {
    const fs::path dir = objscan::testing::make_temp_dir("empty_" + std::to_string(bad));
    BrokenSource src(bad);
    try {
      reconstruct(src, testing::small_hifi(testing::half_resolution_tracker()), dir);
      ADD_FAILURE() << "no error for a scan without frames";
    } catch (const InvalidArgument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("broken-scan: no frame could be tracked"));
      EXPECT_THAT(e.what(), ::testing::HasSubstr(std::to_string(bad) + " unreadable"));
    }
    EXPECT_FALSE(fs::exists(dir / "mesh.ply"));
    EXPECT_FALSE(fs::exists(dir / "report.json"));
  }
}

TEST(HifiBadInput, BadOptionsNameTheField) {
  const auto expect_error = [](const HifiOptions& o, const char* field) {
    try {
      o.check();
      ADD_FAILURE() << "no error for a bad " << field;
    } catch (const InvalidArgument& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(field));
    }
  };
  HifiOptions o;
  o.fragment.frames_per_fragment = 1;
  expect_error(o, "frames_per_fragment");
  o = {};
  o.fragment.keyframe_interval = 0;
  expect_error(o, "keyframe_interval");
  o = {};
  o.fragment.cloud_voxel_m = -1.0;
  expect_error(o, "cloud_voxel_m");
  o = {};
  o.threads = -2;
  expect_error(o, "threads");
  o = {};
  o.tracker.recovery_frames = -1;
  expect_error(o, "recovery_frames");
  // reconstruct() checks before it writes anything.
  const fs::path dir = objscan::testing::make_temp_dir("bad_options");
  pipeline::testing::SynthSource src("tabletop", "orbit", testing::closed_orbit(10));
  o = {};
  o.fragment.preference_loop_closure = 0.0;
  EXPECT_THROW(reconstruct(src, o, dir), InvalidArgument);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace objscan::hifi
