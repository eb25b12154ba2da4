// objscan info <scan>: what a scan holds (io::summarize_scan), as text or JSON.
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/commands/scan.h"
#include "objscan/core/error.h"
#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"
#include "objscan/io/scan_summary.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

struct InfoArgs {
  std::string scan;
  bool json = false;
  std::string format = "auto";
  std::string intrinsics;
  std::string camera;  // "fx,fy,cx,cy"
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double depth_scale = 0;
  std::size_t max_frames = 0;
  std::size_t list = 20;
  FrameSelectionArgs frames;
  CLI::Option* fx_opt = nullptr;
  CLI::Option* depth_scale_opt = nullptr;
};

io::SourceOptions source_options(const InfoArgs& a) {
  io::SourceOptions o;
  o.format = io::parse_source_format(a.format);
  if (!a.intrinsics.empty()) o.intrinsics_file = a.intrinsics;
  if (!a.camera.empty()) o.camera = commands::parse_camera(a.camera);
  if (a.fx_opt->count() > 0) {
    require(!o.camera, "give either --camera or --fx/--fy/--cx/--cy");
    o.camera = PinholeCamera{a.fx, a.fy, a.cx, a.cy, 640, 480};
  }
  if (a.depth_scale_opt->count() > 0) o.depth_scale_per_m = a.depth_scale;
  o.frames = a.frames.selection();
  return o;
}

std::string list_numbers(const std::vector<std::int64_t>& v, std::size_t total) {
  std::string out = fmt::format("{}", fmt::join(v, ", "));
  if (total > v.size()) out += fmt::format(", ... ({} in all)", total);
  return out;
}

// "none missing", "missing: 4, 7", or why gaps are not counted.
std::string missing_text(const io::ScanSummary& s) {
  if (!s.missing_counted) return fmt::format("missing frames not counted (stride {})", s.selection.stride);
  return s.missing_count == 0 ? "none missing" : "missing: " + list_numbers(s.missing, s.missing_count);
}

void print_text(const io::ScanSummary& s) {
  const PinholeCamera& c = s.camera;
  fmt::print("scan          {}\n", s.path);
  fmt::print("format        {}\n", s.format);
  fmt::print("frames        {} read ({} ok, {} bad)\n", s.frames_read, s.frames_ok, s.frames_bad);
  if (!s.selection.keeps_all()) fmt::print("selection     {}\n", s.selection.describe());
  fmt::print("frame numbers {}..{}, {}\n", s.first_index, s.last_index, missing_text(s));
  fmt::print("resolution    {}x{}\n", c.width, c.height);
  fmt::print("intrinsics    fx={} fy={} cx={} cy={}  [{}]\n", c.fx, c.fy, c.cx, c.cy, s.camera_origin);
  fmt::print("depth scale   {} units per metre\n", s.depth_scale_per_m);
  if (s.has_timestamps)
    fmt::print("duration      {:.3f} s ({:.2f} Hz), {}\n", s.duration_s, s.rate_hz,
               s.out_of_order_count == 0 ? std::string("timestamps in order")
                                         : "out-of-order timestamps at frames " +
                                               list_numbers(s.out_of_order, s.out_of_order_count));
  else
    fmt::print("duration      unknown (the format has no timestamps)\n");
  fmt::print("depth         {:.1f}% valid, {:.3f} to {:.3f} m (p1 {:.3f}, median {:.3f}, p99 {:.3f})\n",
             100.0 * s.depth.valid_fraction, s.depth.min_m, s.depth.max_m, s.depth.p01_m, s.depth.p50_m,
             s.depth.p99_m);
  fmt::print("ground truth  {} of {} frames read\n", s.frames_with_ground_truth, s.frames_ok);
  for (const std::string& m : s.bad_messages) fmt::print("bad frame     {}\n", m);
}

void run(const InfoArgs& a) {
  const auto source = io::open_frame_source(a.scan, source_options(a));
  io::ScanSummaryOptions options;
  options.max_frames = a.max_frames;
  options.max_listed = a.list;
  Progress progress("frames", source->frame_count());
  const io::ScanSummary s = io::summarize_scan(*source, options, &progress);
  if (a.json)
    fmt::print("{}\n", commands::scan_summary_json(s).dump(2));
  else
    print_text(s);
}

}  // namespace

void add_info(CLI::App& sub) {
  auto a = std::make_shared<InfoArgs>();
  sub.add_option("scan", a->scan,
                 "scan: Redwood .zip or folder, TUM, 7-Scenes/3DMatch or Open3D folder, .bag, .klg, .sens")
      ->required();
  sub.add_flag("--json", a->json, "print JSON instead of text");
  sub.add_option("--format", a->format, "layout: auto, redwood, tum, 7scenes, open3d, bag, klg, sens, oni")
      ->capture_default_str();
  sub.add_option("--intrinsics", a->intrinsics, "intrinsics file (Open3D JSON or 3x3 K text)");
  sub.add_option("--camera", a->camera, "intrinsics as fx,fy,cx,cy");
  a->fx_opt = sub.add_option("--fx", a->fx, "focal length x (with --fy --cx --cy)");
  auto* fy = sub.add_option("--fy", a->fy, "focal length y");
  auto* cx = sub.add_option("--cx", a->cx, "principal point x");
  auto* cy = sub.add_option("--cy", a->cy, "principal point y");
  a->fx_opt->needs(fy, cx, cy);
  fy->needs(a->fx_opt);
  cx->needs(a->fx_opt);
  cy->needs(a->fx_opt);
  a->depth_scale_opt = sub.add_option("--depth-scale", a->depth_scale, "raw depth units per metre (1000 = mm)");
  sub.add_option("--max-frames", a->max_frames, "read at most N frames (0 = all)")->capture_default_str();
  add_frame_selection(sub, a->frames);
  sub.add_option("--list", a->list, "list at most N bad frames / missing numbers")->capture_default_str();
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
