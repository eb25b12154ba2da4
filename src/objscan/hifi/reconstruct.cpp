#include "objscan/hifi/reconstruct.h"

#include <chrono>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/core/parallel.h"
#include "objscan/hifi/digest.h"
#include "objscan/hifi/stages.h"
#include "objscan/pipeline/reconstruct.h"

namespace objscan::hifi {

namespace fs = std::filesystem;

HifiResult reconstruct(io::FrameSource& source, const HifiOptions& hifi_options, const fs::path& outdir,
                       const StageCallback& on_progress) {
  hifi_options.check();
  HifiOptions options = hifi_options;
  pipeline::set_frame_times(options.tracker, source);
  const ThreadLimit limit(options.threads);
  pipeline::create_output_folder(outdir);
  const auto t0 = std::chrono::steady_clock::now();
  HifiResult r;
  const std::string input_digest = digest(detail::input_json(source).dump());
  const std::vector<std::string> digests = detail::run_fragments(source, options, outdir, input_digest, on_progress, r);
  r.seconds.fragments = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  require(!r.fragments.empty(), "{}: no frame could be tracked ({} read, {} unreadable)", source.path().string(),
          r.frames_read, r.frames_unreadable);
  for (const Fragment& f : r.fragments) {
    r.loop_closures_found += f.stats.loop_closures_found;
    r.loop_closures_pruned += f.stats.loop_closures_pruned;
  }
  for (std::size_t s = 0; s + 1 < r.fragments.size(); ++s) r.lost_borders += r.fragments[s].lost ? 1 : 0;
  std::string all;
  for (const std::string& d : digests) all += d;
  const std::string scene_digest = detail::run_scene(options, outdir, digest(all), on_progress, r);
  r.status = detail::hifi_status(r);
  r.frames_tracked = detail::tracked_frames(r.fragments);
  detail::run_integration(source, options, outdir, scene_digest, on_progress, r);
  r.seconds.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.report = detail::make_report(source, options, r);
  write_file_atomic(outdir / "report.json", r.report.dump(2) + "\n");
  return r;
}

const char* to_string(HifiStatus status) {
  switch (status) {
    case HifiStatus::kSuccess: return "success";
    case HifiStatus::kPartial: return "partial";
    case HifiStatus::kLost: return "lost";
  }
  return "?";
}

const char* mesh_file_name(HifiStatus status) { return pipeline::mesh_file_name(status != HifiStatus::kLost); }

}  // namespace objscan::hifi
