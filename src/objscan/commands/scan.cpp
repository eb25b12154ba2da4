#include "objscan/commands/scan.h"

#include <array>
#include <exception>

#include "objscan/core/error.h"
#include "objscan/pipeline/report.h"

namespace objscan::commands {

std::span<const Option<ScanSettings>> ScanSettings::options() {
  using S = ScanSettings;
  static const std::array<Option<S>, 7> kOptions{{
      {"format", "scan layout: auto, redwood, tum, 7scenes, open3d, bag, klg, sens, oni", &S::format},
      {"intrinsics", "intrinsics file (Open3D JSON or 3x3 K), overriding the scan's", &S::intrinsics},
      {"camera", "intrinsics as fx,fy,cx,cy, overriding the scan's", &S::camera},
      {"depth_scale", "raw depth units per metre (1000 = mm), overriding the scan's", &S::depth_scale},
      {"stride", "read every K-th frame of those selected, starting with the first (frames keep their own numbers)",
       &S::stride},
      {"first", "first frame to read: the scan's own frame number, inclusive", &S::first},
      {"last", "last frame to read: the scan's own frame number, inclusive", &S::last},
  }};
  return kOptions;
}

io::SourceOptions ScanSettings::source_options() const {
  check_values(*this, options());
  io::SourceOptions o;
  o.format = io::parse_source_format(format);
  if (!intrinsics.empty()) o.intrinsics_file = intrinsics;
  if (!camera.empty()) o.camera = parse_camera(camera);
  o.depth_scale_per_m = depth_scale;
  o.compute_intensity = false;
  o.frames.stride = stride;
  o.frames.first = first;
  o.frames.last = last;
  return o;
}

PinholeCamera parse_camera(const std::string& text) {
  std::array<double, 4> v{};
  std::size_t pos = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::size_t comma = text.find(',', pos);
    const std::string field = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    std::size_t used = 0;
    try {
      v[i] = std::stod(field, &used);
    } catch (const std::exception&) {
      used = std::string::npos;
    }
    require(used == field.size() && !field.empty() && (i == 3) == (comma == std::string::npos),
            "camera \"{}\": expected four numbers fx,fy,cx,cy", text);
    pos = comma + 1;
  }
  PinholeCamera c;
  c.fx = v[0];
  c.fy = v[1];
  c.cx = v[2];
  c.cy = v[3];
  return c;
}

nlohmann::json scan_summary_json(const io::ScanSummary& s) {
  const PinholeCamera& c = s.camera;
  nlohmann::json j;
  j["path"] = s.path;
  j["format"] = s.format;
  j["frames"] = {{"listed", s.frames_listed ? nlohmann::json(*s.frames_listed) : nlohmann::json()},
                 {"read", s.frames_read},
                 {"ok", s.frames_ok},
                 {"bad", s.frames_bad},
                 {"bad_messages", s.bad_messages},
                 {"first_index", s.first_index},
                 {"last_index", s.last_index},
                 {"missing_count", s.missing_counted ? nlohmann::json(s.missing_count) : nlohmann::json()},
                 {"missing", s.missing},
                 {"selection", pipeline::frame_selection_json(s.selection)}};
  j["camera"] = {{"width", c.width}, {"height", c.height},       {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
                 {"cy", c.cy},       {"origin", s.camera_origin}};
  j["depth_scale_per_m"] = s.depth_scale_per_m;
  j["timestamps"] = {{"present", s.has_timestamps},   {"first_s", s.first_timestamp_s},
                     {"last_s", s.last_timestamp_s},  {"duration_s", s.duration_s},
                     {"rate_hz", s.rate_hz},          {"out_of_order_count", s.out_of_order_count},
                     {"out_of_order", s.out_of_order}};
  j["depth"] = {{"valid_fraction", s.depth.valid_fraction},
                {"min_m", s.depth.min_m},
                {"max_m", s.depth.max_m},
                {"p01_m", s.depth.p01_m},
                {"p50_m", s.depth.p50_m},
                {"p99_m", s.depth.p99_m}};
  j["frames_with_ground_truth"] = s.frames_with_ground_truth;
  return j;
}

}  // namespace objscan::commands
