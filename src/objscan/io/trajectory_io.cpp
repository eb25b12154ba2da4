#include "objscan/io/trajectory_io.h"

#include <string>
#include <string_view>

#include <fmt/format.h>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/text_lines.h"

namespace objscan::io {

namespace fs = std::filesystem;
using detail::LineReader;

namespace {

// Tolerance on the last row of a 4x4 pose matrix, which must be (0 0 0 1).
constexpr double kLastRowTolerance = 1e-6;

// Throws FormatError "<file>:<line>: <what>".
template <typename... Args>
[[noreturn]] void throw_at_line(const fs::path& path, int line, fmt::format_string<Args...> what,
                                Args&&... args) {
  throw FormatError(fmt::format("{}:{}: {}", path.string(), line,
                                fmt::format(what, std::forward<Args>(args)...)));
}

// One TUM line "timestamp tx ty tz qx qy qz qw" as a StampedPose.
StampedPose parse_tum_line(const fs::path& path, int line_no, std::string_view line) {
  const auto fields = detail::split_fields(line);
  std::vector<double> v;
  if (fields.size() != 8)
    throw_at_line(path, line_no, "expected 8 numbers (timestamp tx ty tz qx qy qz qw), found {} fields",
                  fields.size());
  if (!detail::parse_doubles(fields, v))
    throw_at_line(path, line_no, "not a number in \"{}\"", line);
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // Eigen's order is (w, x, y, z)
  if (q.norm() < 1e-9) throw_at_line(path, line_no, "quaternion has zero norm");
  StampedPose p;
  p.timestamp_s = v[0];
  p.world_from_camera = pose_from_tq({v[1], v[2], v[3]}, q);
  return p;
}

// Reads 4 matrix rows of 4 numbers from the reader (blank lines are skipped).
Eigen::Matrix4d read_matrix_rows(const fs::path& path, LineReader& reader) {
  Eigen::Matrix4d M;
  std::vector<double> v;
  std::string_view line;
  for (int row = 0; row < 4;) {
    if (!reader.next(line))
      throw_at_line(path, reader.line_number(), "file ends inside a 4x4 matrix (row {} of 4)", row + 1);
    if (detail::is_blank_or_comment(line)) continue;
    const auto fields = detail::split_fields(line);
    if (fields.size() != 4 || !detail::parse_doubles(fields, v))
      throw_at_line(path, reader.line_number(), "expected a matrix row of 4 numbers, found \"{}\"",
                    line);
    for (int c = 0; c < 4; ++c) M(row, c) = v[c];
    ++row;
  }
  const Eigen::RowVector4d last(0, 0, 0, 1);
  if ((M.row(3) - last).cwiseAbs().maxCoeff() > kLastRowTolerance)
    throw_at_line(path, reader.line_number(), "last matrix row is not (0 0 0 1)");
  return M;
}

// Writes a double so that reading it back gives the same bits (fmt's
// shortest round-trip representation).
std::string num(double x) { return fmt::format("{}", x); }

// The TUM columns have no room for a frame number, so objscan writes it as a
// comment line before each pose: "# frame 500". TUM's tools (associate.py,
// evaluate_ate.py, evo) skip '#' lines; our reader gives the pose that index.
constexpr std::string_view kFrameComment = "# frame ";

// True for a "# frame N" line, with n = N; false for any other comment (n untouched).
bool frame_comment(std::string_view line, std::int64_t& n) {
  if (!line.starts_with(kFrameComment)) return false;
  const auto fields = detail::split_fields(line.substr(kFrameComment.size()));
  std::int64_t value = 0;
  if (fields.size() != 1 || !detail::parse_integer(fields[0], value)) return false;
  n = value;
  return true;
}

}  // namespace

// The poses of a text trajectory: parse(reader, line, count) turns each
// non-blank, non-comment line (and any lines after it that it reads) into one.
template <typename Parse>
Trajectory read_poses(const fs::path& path, const char* what, Parse parse) {
  const std::string text = read_file(path);
  LineReader reader(text);
  Trajectory traj;
  std::string_view line;
  while (reader.next(line)) {
    if (detail::is_blank_or_comment(line)) continue;
    traj.push_back(parse(reader, line, traj.size()));
  }
  if (traj.empty()) throw_for_file(path.string(), "no poses (empty {} trajectory)", what);
  return traj;
}

Trajectory read_tum_trajectory(const fs::path& path) {
  const std::string text = read_file(path);
  LineReader reader(text);
  Trajectory traj;
  // A plain flag and value, not std::optional: GCC 12 warns (maybe-uninitialized) on the optional here.
  bool have_frame = false;  // a "# frame N" line not yet followed by its pose
  std::int64_t frame = 0;   // its N
  std::size_t named = 0;    // poses that had one
  std::string_view line;
  while (reader.next(line)) {
    if (detail::is_blank_or_comment(line)) {
      have_frame = frame_comment(line, frame) || have_frame;
      continue;
    }
    StampedPose p = parse_tum_line(path, reader.line_number(), line);
    // All poses named, or none: a mix would pair frame numbers with positions.
    if (have_frame != (named == traj.size()) && !traj.empty())
      throw_at_line(path, reader.line_number(), "{}: every pose needs a \"{}N\" line before it, or none",
                    have_frame ? "this pose has a frame number but earlier ones have none"
                               : "this pose has no frame number but earlier ones have",
                    kFrameComment);
    p.index = have_frame ? frame : static_cast<std::int64_t>(traj.size());
    named += have_frame;
    have_frame = false;
    traj.push_back(p);
  }
  if (traj.empty()) throw_for_file(path.string(), "no poses (empty TUM trajectory)");
  return traj;
}

void write_tum_trajectory(const fs::path& path, const Trajectory& traj) {
  AtomicFile f(path);
  auto& out = f.stream();
  out << "# timestamp tx ty tz qx qy qz qw\n"
      << "# objscan: the comment before each pose names its frame (the scan's own number); where the scan has no "
         "capture times, the timestamp is that number\n";
  for (const StampedPose& p : traj) {
    const Eigen::Vector3d t = p.world_from_camera.translation();
    const Eigen::Quaterniond q(p.world_from_camera.rotation());
    out << fmt::format("{}{}\n{} {} {} {} {} {} {} {}\n", kFrameComment, p.index, num(p.timestamp_s), num(t.x()),
                       num(t.y()), num(t.z()), num(q.x()), num(q.y()), num(q.z()), num(q.w()));
  }
  f.commit();
}

Trajectory read_log_trajectory(const fs::path& path) {
  return read_poses(path, ".log", [&](LineReader& reader, std::string_view line, std::size_t) {
    const auto fields = detail::split_fields(line);
    std::int64_t ids[3];
    if (fields.size() != 3 || !detail::parse_integer(fields[0], ids[0]) ||
        !detail::parse_integer(fields[1], ids[1]) || !detail::parse_integer(fields[2], ids[2]))
      throw_at_line(path, reader.line_number(), "expected a pose header \"id id frame\", found \"{}\"",
                    line);
    StampedPose p;
    p.index = ids[0];
    p.timestamp_s = static_cast<double>(ids[0]);
    p.world_from_camera = pose_from_matrix(read_matrix_rows(path, reader));
    return p;
  });
}

void write_log_trajectory(const fs::path& path, const Trajectory& traj) {
  AtomicFile f(path);
  auto& out = f.stream();
  for (const StampedPose& p : traj) {
    // Open3D writes "i i i+1": two ids, then the 1-based frame number.
    out << fmt::format("{} {} {}\n", p.index, p.index, p.index + 1);
    const Eigen::Matrix4d M = p.world_from_camera.matrix();
    for (int r = 0; r < 4; ++r)
      out << fmt::format("{} {} {} {}\n", num(M(r, 0)), num(M(r, 1)), num(M(r, 2)), num(M(r, 3)));
  }
  f.commit();
}

Pose read_matrix_pose(const fs::path& path) {
  const std::string text = read_file(path);
  LineReader reader(text);
  const Eigen::Matrix4d M = read_matrix_rows(path, reader);
  std::string_view line;
  while (reader.next(line))
    if (!detail::is_blank_or_comment(line))
      throw_at_line(path, reader.line_number(), "unexpected content after the 4x4 matrix");
  return pose_from_matrix(M);
}

TrajectoryFormat detect_trajectory_format(const fs::path& path) {
  if (path.extension() == ".log") return TrajectoryFormat::kLog;
  if (path.extension() == ".txt" || path.extension() == ".tum") return TrajectoryFormat::kTum;
  // Other names: the first data line decides (3 fields = .log header).
  const std::string text = read_file(path);
  LineReader reader(text);
  std::string_view line;
  while (reader.next(line)) {
    if (detail::is_blank_or_comment(line)) continue;
    return detail::split_fields(line).size() == 3 ? TrajectoryFormat::kLog : TrajectoryFormat::kTum;
  }
  return TrajectoryFormat::kTum;
}

Trajectory read_trajectory(const fs::path& path) {
  if (!fs::exists(path)) throw_for_file<IoError>(path.string(), "no such file");
  return detect_trajectory_format(path) == TrajectoryFormat::kLog ? read_log_trajectory(path)
                                                                  : read_tum_trajectory(path);
}

void write_trajectory(const fs::path& path, const Trajectory& traj) {
  if (path.extension() == ".log")
    write_log_trajectory(path, traj);
  else
    write_tum_trajectory(path, traj);
}

}  // namespace objscan::io
