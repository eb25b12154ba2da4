#include "reconstruct_hifi.h"

#include <memory>

#include <fmt/format.h>

#include "objscan/core/progress.h"

namespace objscan::cli {

namespace {

void print_summary(const hifi::HifiResult& r, const std::string& outdir) {
  const hifi::StageSeconds& s = r.seconds;
  fmt::print("success: {} frames tracked in {} fragments ({} reused), {} borders without odometry\n",
             r.trajectory.size(), r.fragments.size(), r.reused.fragments.size(), r.lost_borders);
  fmt::print("loop closures in fragments: {} found, {} pruned\n", r.loop_closures_found, r.loop_closures_pruned);
  fmt::print("seconds: fragments {:.1f}, registration {:.1f}{}, refinement {:.1f}{}, integration {:.1f}{}; total {:.1f}\n",
             s.fragments, s.registration, r.reused.registration ? " (reused)" : "", s.refinement,
             r.reused.refinement ? " (reused)" : "", s.integration, r.reused.integration ? " (reused)" : "", s.total);
  if (r.mesh_triangles > 0)
    fmt::print("mesh: {}/mesh.ply ({} vertices, {} triangles)\n", outdir, r.mesh_vertices, r.mesh_triangles);
  fmt::print("trajectory: {0}/trajectory.txt, {0}/trajectory.log; report: {0}/report.json\n", outdir);
}

}  // namespace

void run_hifi(io::FrameSource& source, const std::string& output, const hifi::HifiOptions& options, bool json) {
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
}

}  // namespace objscan::cli
