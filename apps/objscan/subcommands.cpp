#include "subcommands.h"

namespace objscan::cli {

std::span<const Subcommand> subcommands() {
  static const Subcommand kTable[] = {
      {"version", "print the version of objscan", &add_version},
      {"info", "describe a scan: format, frames, intrinsics, timing, depth", &add_info},
      {"eval", "evaluate a trajectory (ATE/RPE) or a mesh (accuracy, completeness, F-score)", &add_eval},
      {"dataset", "catalog, download, screen, batch-reconstruct (local or SLURM) and report a scan collection",
       &add_dataset},
      {"synth", "render a synthetic RGB-D scan with exact ground truth as a Redwood zip", &add_synth},
      {"integrate", "fuse a scan at known poses into a TSDF and write its coloured mesh (PLY)", &add_integrate},
      {"reconstruct", "track a scan frame to model (hybrid odometry), fuse it; mesh, trajectory, report",
       &add_reconstruct},
      {"inspect", "judge a reconstruction without ground truth: consistency, tracking, mesh; verdict, thumbnail",
       &add_inspect},
      {"record", "record scans from a camera, a recording or a synthetic scene (window, or --no-window)", &add_record},
  };
  return kTable;
}

}  // namespace objscan::cli
