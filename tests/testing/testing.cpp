#include "testing/testing.h"

#include <cstdio>
#include <cstdlib>

#include <sys/wait.h>
#include <unistd.h>

namespace objscan::testing {

namespace fs = std::filesystem;

static fs::path source_dir() {
  if (const char* s = std::getenv("OBJSCAN_SOURCE_DIR")) return s;
  return OBJSCAN_SOURCE_DIR_DEFAULT;
}

std::optional<fs::path> shared_data_dir() {
  if (const char* s = std::getenv("OBJSCAN_SHARED_DATA")) {
    if (fs::is_directory(s)) return fs::path(s);
    return std::nullopt;
  }
  const fs::path p = source_dir().parent_path() / "shared" / "data";
  if (fs::is_directory(p)) return p;
  return std::nullopt;
}

std::optional<fs::path> shared_data(const std::string& sub) {
  const auto root = shared_data_dir();
  if (!root) return std::nullopt;
  const fs::path p = *root / sub;
  if (fs::exists(p)) return p;
  return std::nullopt;
}

fs::path objscan_binary() {
  if (const char* s = std::getenv("OBJSCAN_BINARY")) return s;
  return OBJSCAN_BINARY_DEFAULT;
}

fs::path fixtures_dir() { return source_dir() / "tests" / "data"; }

fs::path make_temp_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string tag = name;
  if (info)
    tag += std::string("_") + info->test_suite_name() + "_" + info->name();
  else  // a suite's fixture (SetUpTestSuite): ctest runs each test of the suite in its own process, at once
    tag += "_" + std::to_string(::getpid());
  for (char& c : tag)
    if (c == '/') c = '_';
  const fs::path p = fs::temp_directory_path() / "objscan-tests" / tag;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

Pose random_pose(std::mt19937_64& rng, double max_angle_rad, double max_t) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  axis.normalize();
  const double angle = std::abs(u(rng)) * max_angle_rad;
  Vector6d xi;
  xi.head<3>() = axis * angle;
  xi.tail<3>() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * max_t;
  Pose T = se3_exp(xi);
  T.translation() = xi.tail<3>();
  return T;
}

CliRun run_objscan(const std::string& args, const std::string& prefix) {
  CliRun r;
  const std::string cmd = prefix + objscan_binary().string() + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace objscan::testing
