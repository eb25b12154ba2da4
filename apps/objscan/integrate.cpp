// objscan integrate: TSDF fusion of a scan at known poses (commands/integrate.h)
// and its coloured mesh (marching cubes) as binary PLY:
//   mesh.ply              the mesh;
//   mesh.report.json      options, counts, memory and timings, to reproduce it;
//   --preview DIR         raycast views of the volume (colour | shaded normals)
//                         from 4 of the frames' poses and one 1.5 m behind the middle one.
#include "objscan/commands/integrate.h"

#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "objscan/core/progress.h"
#include "objscan/io/frame_source.h"
#include "option_table_cli.h"
#include "subcommands.h"

namespace objscan::cli {

namespace {

namespace fs = std::filesystem;

struct IntegrateArgs {
  std::string scan;
  std::string output;
  FrameSelectionArgs frames;
  commands::IntegrateSettings settings;  // every other option
};

void run(const IntegrateArgs& a) {
  require(!a.output.empty(), "integrate: give the output mesh with -o mesh.ply");
  require(fs::path(a.output).extension() == ".ply", "-o {}: the mesh must be a .ply file", a.output);
  a.settings.check();
  io::SourceOptions so;
  so.compute_intensity = false;
  so.load_ground_truth = a.settings.poses.empty();
  so.frames = a.frames.selection();
  const auto src = io::open_frame_source(a.scan, so);
  const std::size_t max_frames = a.settings.max_frames;
  Progress progress("frames", max_frames ? std::optional<std::size_t>(max_frames) : src->frame_count());
  const commands::IntegrateResult r = commands::integrate(
      *src, a.settings, a.output,
      [&](std::size_t done, std::size_t blocks) { progress.update(done, fmt::format("{} blocks", blocks)); });
  progress.finish();
  const nlohmann::json& j = r.report;
  const nlohmann::json& ms = j["ms_per_frame"];
  fmt::print("{}: {} frames fused ({} without a pose, {} unreadable), {} blocks, {:.0f} MB\n", a.scan, r.frames,
             r.skipped_no_pose, r.unreadable, r.blocks, r.memory_mb);
  fmt::print(
      "per frame: read {:.1f} ms, allocate {:.1f} ms, prepare {:.1f} ms, fuse {:.1f} ms; {:.0f} blocks touched\n",
      ms["read"].get<double>(), ms["allocate"].get<double>(), ms["prepare"].get<double>(), ms["fuse"].get<double>(),
      j["blocks_touched_per_frame"].get<double>());
  fs::path report_path = a.output;
  report_path.replace_extension(".report.json");
  fmt::print("mesh: {} vertices, {} triangles in {:.0f} ms -> {} ({:.0f} ms); report {}\n", r.mesh.vertices.size(),
             r.mesh.triangles.size(), j["mesh"]["extract_ms"].get<double>(), a.output,
             j["mesh"]["write_ms"].get<double>(), report_path.string());
}

}  // namespace

void add_integrate(CLI::App& sub) {
  auto a = std::make_shared<IntegrateArgs>();
  sub.add_option("scan", a->scan, "the scan (Redwood zip or folder, TUM, 7-Scenes, Open3D layout, .bag, .klg, .sens)")
      ->required();
  sub.add_option("-o,--output", a->output, "output mesh (.ply); a .report.json is written beside it")->required();
  add_table_options(sub, a->settings, commands::IntegrateSettings::options());
  add_frame_selection(sub, a->frames);
  sub.callback([a] { run(*a); });
}

}  // namespace objscan::cli
