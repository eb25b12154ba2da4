// Shared test helpers: pose matchers, random poses, and the location of the
// real recordings in ../shared/data (tests that need them GTEST_SKIP when absent).
#pragma once

#include <filesystem>
#include <optional>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "objscan/core/se3.h"

namespace objscan::testing {

// The folder ../shared/data next to the source tree (or $OBJSCAN_SHARED_DATA),
// if it exists.
std::optional<std::filesystem::path> shared_data_dir();
// shared_data_dir() / sub if it exists.
std::optional<std::filesystem::path> shared_data(const std::string& sub);
// The built objscan CLI ($OBJSCAN_BINARY, else the one this build made).
std::filesystem::path objscan_binary();
// What a run of the objscan CLI gave: its exit code (-1 if it did not exit
// normally) and its stdout and stderr together.
struct CliRun {
  int code = -1;
  std::string out;
};
// Runs `objscan <args>` (args as a shell would split them) and waits for it;
// `prefix` goes before the binary (e.g. "xvfb-run -a ").
CliRun run_objscan(const std::string& args, const std::string& prefix = "");
// The committed fixtures under tests/data.
std::filesystem::path fixtures_dir();
// A fresh, empty temporary folder for one test, removed by the caller or left in /tmp.
std::filesystem::path make_temp_dir(const std::string& name);

// A random pose: rotation angle up to max_angle_rad, translation up to max_t per axis.
Pose random_pose(std::mt19937_64& rng, double max_angle_rad = 3.0, double max_t = 2.0);

// PoseNear(expected, rot_tol_rad, trans_tol_m): the rotation between the two
// is at most rot_tol and the translations differ by at most trans_tol.
MATCHER_P3(PoseNear, expected, rot_tol, trans_tol, "") {
  const double dr = objscan::rotation_distance(arg, expected);
  const double dt = objscan::translation_distance(arg, expected);
  *result_listener << "rotation differs by " << dr << " rad, translation by " << dt << " m";
  return dr <= rot_tol && dt <= trans_tol;
}

}  // namespace objscan::testing

// Skips the test with the reason if a shared data folder is missing.
#define OBJSCAN_REQUIRE_SHARED(var, sub)                                       \
  const auto var##_opt = ::objscan::testing::shared_data(sub);                 \
  if (!var##_opt) GTEST_SKIP() << "../shared/data/" << (sub) << " is absent"; \
  const std::filesystem::path var = *var##_opt
