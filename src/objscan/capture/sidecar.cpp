#include "objscan/capture/sidecar.h"

#include <nlohmann/json.hpp>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"

namespace objscan::capture {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json camera_json(const PinholeCamera& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
}

PinholeCamera camera_from(const json& j) {
  PinholeCamera c;
  c.width = j.at("width").get<int>();
  c.height = j.at("height").get<int>();
  c.fx = j.at("fx").get<double>();
  c.fy = j.at("fy").get<double>();
  c.cx = j.at("cx").get<double>();
  c.cy = j.at("cy").get<double>();
  return c;
}

}  // namespace

std::string utc_time_text(std::time_t t) {
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

double RecordingSidecar::duration_s() const {
  if (frames <= 0) return 0.0;
  const double period = device.fps > 0 ? 1.0 / device.fps : 0.0;
  return static_cast<double>(last_timestamp_us - first_timestamp_us) * 1e-6 + period;
}

fs::path sidecar_path(const fs::path& folder, std::string_view name) {
  return folder / (std::string(name) + ".recording.json");
}

std::string sidecar_json(const RecordingSidecar& s) {
  const DeviceInfo& d = s.device;
  json j = {
      {"format", "objscan recording"},
      {"version", 1},
      {"name", s.name},
      {"state", s.state},
      {"layout", s.layout},
      {"device",
       {{"spec", d.spec},
        {"kind", d.kind},
        {"name", d.name},
        {"serial", d.serial},
        {"fps", d.fps},
        {"camera_origin", d.camera_origin}}},
      {"camera", camera_json(d.camera)},
      {"color_registered", d.color_registered},
      {"depth_units", "mm"},
      {"start_time", s.start_time},
      {"start_unix_s", s.start_unix_s},
      {"frames",
       {{"written", s.frames},
        {"first", s.first_frame},
        {"last", s.last_frame},
        {"first_timestamp_us", s.first_timestamp_us},
        {"last_timestamp_us", s.last_timestamp_us},
        {"torn", s.torn_frames}}},
      {"duration_s", s.duration_s()},
      {"dropped", {{"device", s.dropped_device}, {"queue", s.dropped_queue}, {"total", s.dropped()}}},
      {"bytes", s.bytes},
      {"stopped", {{"reason", s.stop_reason}, {"detail", s.stop_detail}}},
      {"encoding", {{"jpeg_quality", s.jpeg_quality}, {"png_level", s.png_level}, {"encoders", s.encoders}}},
      {"app", s.app},
      {"operator", {{"mode", s.mode}, {"category", s.category}, {"mark", s.mark}}},
  };
  return j.dump(2) + "\n";
}

RecordingSidecar parse_sidecar(const std::string& text, const std::string& origin) {
  try {
    const json j = json::parse(text);
    if (j.value("format", std::string()) != "objscan recording")
      throw_for_file(origin, "not an objscan recording sidecar (no \"format\": \"objscan recording\")");
    RecordingSidecar s;
    s.name = j.at("name").get<std::string>();
    s.state = j.at("state").get<std::string>();
    s.layout = j.value("layout", std::string("zip"));
    const json& d = j.at("device");
    s.device.spec = d.value("spec", std::string());
    s.device.kind = d.value("kind", std::string());
    s.device.name = d.value("name", std::string());
    s.device.serial = d.value("serial", std::string());
    s.device.fps = d.value("fps", 30.0);
    s.device.camera_origin = d.value("camera_origin", std::string());
    s.device.camera = camera_from(j.at("camera"));
    s.device.color_registered = j.value("color_registered", true);
    s.start_time = j.value("start_time", std::string());
    s.start_unix_s = j.value("start_unix_s", 0.0);
    const json& f = j.at("frames");
    s.frames = f.value("written", std::int64_t{0});
    s.first_frame = f.value("first", std::int64_t{0});
    s.last_frame = f.value("last", std::int64_t{0});
    s.first_timestamp_us = f.value("first_timestamp_us", std::int64_t{0});
    s.last_timestamp_us = f.value("last_timestamp_us", std::int64_t{0});
    s.torn_frames = f.value("torn", std::int64_t{0});
    const json& dr = j.at("dropped");
    s.dropped_device = dr.value("device", std::int64_t{0});
    s.dropped_queue = dr.value("queue", std::int64_t{0});
    s.bytes = j.value("bytes", std::uint64_t{0});
    s.stop_reason = j.at("stopped").value("reason", std::string());
    s.stop_detail = j.at("stopped").value("detail", std::string());
    if (j.contains("encoding")) {
      s.jpeg_quality = j["encoding"].value("jpeg_quality", 0);
      s.png_level = j["encoding"].value("png_level", 0);
      s.encoders = j["encoding"].value("encoders", 0);
    }
    s.app = j.value("app", std::string());
    if (j.contains("operator")) {
      s.mode = j["operator"].value("mode", std::string("unknown"));
      s.category = j["operator"].value("category", std::string());
      s.mark = j["operator"].value("mark", std::string("none"));
    }
    return s;
  } catch (const json::exception& e) {
    throw_for_file(origin, "not a readable recording sidecar: {}", e.what());
  }
}

void write_sidecar(const fs::path& file, const RecordingSidecar& s, const WriteFile& write) {
  const std::string text = sidecar_json(s);
  if (write)
    write(file, text);
  else
    write_whole_file(file, text);
}

RecordingSidecar read_sidecar(const fs::path& file) { return parse_sidecar(read_file(file), file.string()); }

bool valid_mode(std::string_view mode) { return mode == "stationary" || mode == "handheld" || mode == "unknown"; }
bool valid_mark(std::string_view mark) { return mark == "good" || mark == "bad" || mark == "none"; }

}  // namespace objscan::capture
