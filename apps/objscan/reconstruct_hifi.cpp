#include "reconstruct_hifi.h"

#include <memory>
#include <string>

#include <fmt/format.h>

#include "objscan/core/progress.h"
#include "objscan/pipeline/reconstruct.h"

namespace objscan::cli {

namespace {

void print_summary(const hifi::HifiResult& r, const std::string& outdir) {
  const hifi::StageSeconds& s = r.seconds;
  fmt::print("{}: {} frames tracked in {} fragments ({} reused), {} borders without odometry, {} frames placed\n",
             hifi::to_string(r.status), r.frames_tracked, r.fragments.size(), r.reused.fragments.size(), r.lost_borders,
             r.trajectory.size());
  fmt::print("loop closures in fragments: {} found, {} pruned\n", r.loop_closures_found, r.loop_closures_pruned);
  fmt::print("seconds: fragments {:.1f}, registration {:.1f}{}, refinement {:.1f}{}, integration {:.1f}{}; total {:.1f}\n",
             s.fragments, s.registration, r.reused.registration ? " (reused)" : "", s.refinement,
             r.reused.refinement ? " (reused)" : "", s.integration, r.reused.integration ? " (reused)" : "", s.total);
  if (r.mesh_triangles > 0)
    fmt::print("mesh: {}/{} ({} vertices, {} triangles{})\n", outdir,
               hifi::mesh_file_name(r.status), r.mesh_vertices, r.mesh_triangles,
               r.status == hifi::HifiStatus::kLost ? ", the placed fragments only" : "");
  fmt::print("trajectory: {0}/trajectory.txt, {0}/trajectory.log; report: {0}/report.json\n", outdir);
}

// "fragment 2 (frames 57-80), ..." for the unplaced fragments.
std::string unplaced_list(const hifi::HifiResult& r) {
  std::string out;
  for (std::size_t s = 0; s < r.fragments.size(); ++s) {
    if (r.placed[s]) continue;
    const hifi::Fragment& f = r.fragments[s];
    out += fmt::format("{}fragment {} (frames {}-{})", out.empty() ? "" : ", ", f.id, f.frames.front().index,
                       f.frames.back().index);
  }
  return out;
}

}  // namespace

std::optional<std::string> run_hifi(io::FrameSource& source, const std::string& output,
                                    const hifi::HifiOptions& options, bool json) {
  options.check();
  std::unique_ptr<Progress> progress;
  std::string stage;
  const hifi::HifiResult r = hifi::reconstruct(
      source, options, output, [&](std::string_view s, std::size_t done, std::optional<std::size_t> total) {
        if (s != stage) {
          if (progress) progress->finish();
          stage = s;
          progress = std::make_unique<Progress>(stage, total);
        }
        progress->update(done);
      });
  if (progress) progress->finish();
  if (json)
    fmt::print("{}\n", r.report.dump(2));
  else
    print_summary(r, output);
  if (r.status == hifi::HifiStatus::kPartial)
    fmt::print(stderr,
               "objscan: warning: {}: tracking was lost ({} of {} frames tracked, {} fragment borders without "
               "odometry); registration placed every fragment, see {}/report.json\n",
               source.path().string(), r.frames_tracked, r.frames_read, r.lost_borders, output);
  if (r.status != hifi::HifiStatus::kLost) return std::nullopt;
  const std::string mesh = options.write_mesh ? fmt::format("the mesh is partial ({}/{}, no {}), ", output,
                                                             hifi::mesh_file_name(r.status),
                                                             pipeline::mesh_file_name(true))
                                               : "";
  return fmt::format("{}: tracking lost and {} could not be placed: {}the trajectory leaves their frames out, see "
                     "{}/report.json",
                     source.path().string(), unplaced_list(r), mesh, output);
}

}  // namespace objscan::cli
