// The files of a reconstruction folder, and the scan its report names.
#include <cstdio>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/inspect/inspect.h"

namespace objscan::inspect {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path first_existing(const fs::path& dir, std::initializer_list<const char*> names) {
  std::error_code ec;
  for (const char* n : names)
    if (fs::is_regular_file(dir / n, ec)) return dir / n;
  return {};
}

// "640x480 fx=525 fy=525 cx=319.5 cy=239.5" (PinholeCamera::to_string).
std::optional<PinholeCamera> parse_camera(const std::string& s) {
  PinholeCamera c;
  if (std::sscanf(s.c_str(), "%dx%d fx=%lf fy=%lf cx=%lf cy=%lf", &c.width, &c.height, &c.fx, &c.fy, &c.cx, &c.cy) != 6)
    return std::nullopt;
  try {
    c.check();
  } catch (const InvalidArgument&) {
    return std::nullopt;
  }
  return c;
}

std::optional<std::int64_t> bound(const json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number_integer() ? std::optional<std::int64_t>(it->get<std::int64_t>()) : std::nullopt;
}

}  // namespace

ReconstructionFolder read_folder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_for_file<IoError>(dir.string(), "not a folder");
  ReconstructionFolder f;
  f.dir = dir;
  const fs::path report = dir / "report.json";
  if (!fs::is_regular_file(report, ec))
    throw_for_file<IoError>(report.string(), "missing: not a reconstruction folder (objscan reconstruct -o writes it)");
  try {
    f.report = json::parse(read_file(report));
  } catch (const json::exception& e) {
    throw_for_file(report.string(), "not valid JSON: {}", e.what());
  }
  if (!f.report.is_object()) throw_for_file(report.string(), "not a JSON object");
  f.mesh = first_existing(dir, {"mesh.ply"});
  if (f.mesh.empty()) {
    f.mesh = first_existing(dir, {"mesh.partial.ply"});
    f.partial_mesh = !f.mesh.empty();
  }
  f.trajectory = first_existing(dir, {"trajectory.log", "trajectory.txt"});
  f.frame_log = dir / "frames.csv";
  return f;
}

std::optional<PinholeCamera> report_camera(const ReconstructionFolder& f) {
  const json input = f.report.value("input", json::object());
  if (!input.contains("camera") || !input["camera"].is_string()) return std::nullopt;
  return parse_camera(input["camera"].get<std::string>());
}

ScanInput scan_input(const ReconstructionFolder& f, const std::optional<fs::path>& scan) {
  ScanInput in;
  const json input = f.report.value("input", json::object());
  if (scan) {
    in.path = *scan;
  } else {
    if (!input.contains("path") || !input["path"].is_string())
      throw_for_file((f.dir / "report.json").string(), "names no scan (input.path); give the scan with --scan");
    in.path = input["path"].get<std::string>();
  }
  // The reader finds a default camera itself; any other (an override, a file) is passed on.
  if (input.value("camera_origin", "").rfind("default", 0) != 0) in.camera = report_camera(f);
  if (input.contains("depth_scale_per_m") && input["depth_scale_per_m"].is_number())
    in.depth_scale_per_m = input["depth_scale_per_m"].get<double>();
  const json sel = input.value("frames", json::object());
  in.frames.stride = sel.value("stride", std::int64_t{1});
  in.frames.first = bound(sel, "first");
  in.frames.last = bound(sel, "last");
  return in;
}

}  // namespace objscan::inspect
