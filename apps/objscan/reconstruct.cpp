// objscan reconstruct: the fast pipeline (pipeline/reconstruct.h) on any scan
// io reads: frame-to-model tracking with the hybrid odometry of eq. (1) of
// Choi et al. 2016, TSDF fusion, a coloured mesh, the trajectory and a
// report. Exit 0 when tracking held; 3 when the scan was lost (one line
// saying at which frame and why; no mesh.ply is written, mesh.partial.ply
// holds what was fused before).
#include "objscan/commands/reconstruct.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"
#include "objscan/pipeline/reconstruct.h"
#include "option_table_cli.h"
#include "reconstruct_hifi.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

constexpr int kExitLost = 3;

// --json-progress: {"progress": {"done": N, "total": M, "status": "tracking"}}
// lines on stdout, at most five a second (and the last one).
class JsonProgress {
 public:
  JsonProgress(bool on, std::optional<std::size_t> total) : on_(on), total_(total) {}
  void update(std::size_t done, const std::string& status, bool last = false) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!last && now - printed_ < std::chrono::milliseconds(200)) return;
    printed_ = now;
    nlohmann::json p = {{"done", done}, {"status", status}};
    p["total"] = total_ ? nlohmann::json(*total_) : nlohmann::json(nullptr);
    fmt::print("{}\n", nlohmann::json{{"progress", p}}.dump());
    std::fflush(stdout);
  }

 private:
  bool on_;
  std::optional<std::size_t> total_;
  std::chrono::steady_clock::time_point printed_{};
};

struct ReconstructArgs {
  std::string scan;
  std::string output;
  std::string format = "auto";
  std::string intrinsics;
  bool json = false;
  bool json_progress = false;  // one JSON line per progress update on stdout (objscan record's jobs read them)
  FrameSelectionArgs frames;
  commands::ReconstructSettings settings;  // every other option (commands/reconstruct.h)
};

void print_summary(const pipeline::ReconstructResult& r, const std::string& outdir) {
  const pipeline::StageMedians& m = r.medians;
  fmt::print("{}: {} of {} frames tracked, {:.1f} frames/s ({} unreadable, {} rejected)\n", pipeline::to_string(r.status),
             r.frames_tracked, r.frames_read, r.frames_per_second, r.frames_unreadable, r.frames_rejected);
  for (const tracking::Gap& g : r.gaps)
    fmt::print("gap: frames {}-{} ({} frames, {:.2f} s) skipped, not fused ({}: {}); tracking resumed\n", g.first_index,
               g.last_index, g.frames, g.seconds, tracking::to_string(g.reason), g.detail);
  if (r.unfinished_gap)
    fmt::print("gap: frames {}-{} at the end skipped, not fused ({}: {}); the scan ended before tracking resumed\n",
               r.unfinished_gap->first_index, r.unfinished_gap->last_index, tracking::to_string(r.unfinished_gap->reason),
               r.unfinished_gap->detail);
  fmt::print("median ms per frame: read {:.1f} (decode {:.1f}), preprocess {:.1f}, prepare {:.1f}, odometry {:.1f}, "
             "integrate {:.1f}, raycast {:.1f}; frame {:.1f}\n",
             m.read_ms, m.decode_ms, m.preprocess_ms, m.prepare_ms, m.odometry_ms, m.integrate_ms, m.raycast_ms,
             m.frame_ms);
  if (!r.mesh_path.empty())
    fmt::print("mesh: {} ({} vertices, {} triangles)\n", r.mesh_path.string(), r.mesh_vertices, r.mesh_triangles);
  fmt::print("trajectory: {0}/trajectory.txt, {0}/trajectory.log; report: {0}/report.json\n", outdir);
}

void run(const ReconstructArgs& a) {
  io::SourceOptions so;
  so.format = io::parse_source_format(a.format);
  if (!a.intrinsics.empty()) so.intrinsics_file = a.intrinsics;
  // Preprocessing makes the intensity from the colour (once registered,
  // where the sensor needs it): the reader need not.
  so.compute_intensity = false;
  so.frames = a.frames.selection();
  // Bad options are reported before the scan is read.
  a.settings.check();
  const auto src = io::open_frame_source(a.scan, so);
  const commands::ModeDecision mode = commands::decide_mode(a.settings, *src);
  const bool handheld = mode.mode == segment::ScanMode::kHandheld;
  if (!a.json && !a.json_progress && a.settings.mode == "auto")
    fmt::print("mode: {} ({})\n", segment::to_string(mode.mode), mode.report["evidence"]["reason"].get<std::string>());
  if (a.settings.pipeline == "hifi" && handheld && !a.json)
    fmt::print(
        "--pipeline hifi is for a camera moving around the object: a handheld scan takes the handheld pipeline\n");
  if (a.settings.pipeline == "hifi" && !handheld) {
    if (auto lost = run_hifi(*src, a.output, a.settings.hifi_options(src.get()), a.json))
      throw ExitWith{kExitLost, *lost};
    return;
  }
  const std::size_t max_frames = a.settings.max_frames;
  const auto total = max_frames ? std::optional<std::size_t>(max_frames) : src->frame_count();
  Progress progress("frames", total);
  if (a.json_progress) progress.set_enabled(false);
  JsonProgress json_progress(a.json_progress, total);
  const pipeline::ReconstructResult r = commands::reconstruct_fast(
      a.settings, *src, mode, a.output, [&](const tracking::FrameReport& f, std::size_t done) {
        progress.update(done, tracking::to_string(f.state));
        json_progress.update(done, tracking::to_string(f.state));
      });
  progress.finish();
  json_progress.update(r.frames_read, pipeline::to_string(r.status), true);
  if (a.json)
    fmt::print("{}\n", r.report.dump(2));
  else
    print_summary(r, a.output);
  if (!r.success)
    throw ExitWith{kExitLost, fmt::format("{}: tracking lost at frame {} ({}: {}); no mesh.ply written, see {}/report.json",
                                          a.scan, r.loss->frame_index, tracking::to_string(r.loss->reason),
                                          r.loss->detail, a.output)};
}

}  // namespace

void add_reconstruct(CLI::App& sub) {
  auto a = std::make_shared<ReconstructArgs>();
  sub.add_option("scan", a->scan, "the scan (Redwood zip or folder, TUM, 7-Scenes, Open3D layout, .bag, .klg, .sens)")
      ->required();
  sub.add_option("-o,--output", a->output, "output folder: mesh.ply, trajectory.txt/.log, report.json")->required();
  add_table_options(sub, a->settings, commands::ReconstructSettings::options());
  add_frame_selection(sub, a->frames);
  sub.add_option("--format", a->format, "scan layout: auto, redwood, tum, 7scenes, open3d, bag, klg, sens, oni")
      ->capture_default_str();
  sub.add_option("--intrinsics", a->intrinsics, "intrinsics file (Open3D JSON or 3x3 K), overriding the scan's");
  sub.add_flag("--json", a->json, "print report.json instead of the summary");
  sub.add_flag("--json-progress", a->json_progress,
               "print progress as JSON lines on stdout ({\"progress\": {\"done\", \"total\", \"status\"}}) "
               "instead of the terminal's progress bar");
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
