// objscan inspect OUT: automatic quality inspection of a reconstruction folder
// (inspect/inspect.h), without ground truth: consistency of the frames with
// the model by time, the tracker's signals, the mesh's pieces, holes,
// doubled surfaces and coverage, a verdict with its score and reasons
// (OUT/inspection.json) and a thumbnail (OUT/thumbnail.png). Prints one
// line; exit 0 whether accepted or rejected (the verdict is a result), 1 for
// a folder that is not a reconstruction or a scan that cannot be read.
#include "objscan/inspect/inspect.h"

#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "objscan/core/parallel.h"
#include "subcommands.h"
#include "version.h"

namespace objscan::cli {

namespace {

struct InspectArgs {
  std::string folder, scan;
  inspect::InspectOptions options;
  bool no_consistency = false, no_thumbnail = false, json = false;
  int threads = 0;
};

void run_inspect(const InspectArgs& a) {
  inspect::InspectOptions o = a.options;
  o.measure_consistency = !a.no_consistency;
  o.write_thumbnail = !a.no_thumbnail;
  o.version = kVersion;
  o.check();
  ThreadLimit limit(a.threads);
  const auto scan = a.scan.empty() ? std::nullopt : std::optional<std::filesystem::path>(a.scan);
  const inspect::Inspection r = inspect::inspect(a.folder, o, scan);
  if (a.json) {
    fmt::print("{}\n", inspect::to_json(r, o).dump(2));
    return;
  }
  fmt::print("{}: {}\n", a.folder, inspect::summary_line(r));
}

}  // namespace

void add_inspect(CLI::App& sub) {
  auto a = std::make_shared<InspectArgs>();
  inspect::InspectOptions& o = a->options;
  inspect::VerdictThresholds& t = o.thresholds;
  sub.add_option("folder", a->folder, "a reconstruction folder (objscan reconstruct -o, fast or hifi)")->required();
  sub.add_option("--scan", a->scan, "the scan it was made from (default: the one its report.json names)");
  sub.add_flag("--no-consistency", a->no_consistency,
               "do not read the scan: judge from the mesh and the tracker's signals only");
  sub.add_flag("--no-thumbnail", a->no_thumbnail, "do not write thumbnail.png");
  sub.add_option("--thumbnail-size", o.thumbnail.size_px, "thumbnail width and height, pixels")->capture_default_str();
  sub.add_option("--max-frames", o.consistency.max_frames,
                 "frames read for consistency: every k-th so that at most this many are (0 = all)")
      ->capture_default_str();
  sub.add_option("--within", o.consistency.consistency.within_m,
                 "consistency counts depth within this of the model, metres")
      ->capture_default_str();
  sub.add_option("--depth-noise", o.consistency.consistency.noise_sigma_per_m,
                 "the sensor's depth noise sigma = this * z^2 (per metre; 0: --within alone)")
      ->capture_default_str();
  sub.add_option("--noise-k", o.consistency.consistency.noise_k,
                 "depth counts as within when nearer than max(--within, this * sigma(z))")
      ->capture_default_str();
  sub.add_option("--min-within", t.min_within, "reject below this share of the depth within --within of the model")
      ->capture_default_str();
  sub.add_option("--min-window-within", t.min_window_within, "the same for the worst window of frames")
      ->capture_default_str();
  sub.add_option("--max-ghosting", t.max_ghosting, "reject above this share of doubled surface")->capture_default_str();
  sub.add_option("--max-rejected", t.max_rejected_share, "reject above this share of frames the tracker rejected")
      ->capture_default_str();
  sub.add_option("--min-largest-component", t.min_largest_component,
                 "reject when the largest piece of the mesh holds less of its area")
      ->capture_default_str();
  sub.add_option("--max-extra-pieces", t.max_extra_pieces,
                 "reject when the object's region holds more pieces (of 1% of its area) than one plus this (-1: never)")
      ->capture_default_str();
  sub.add_option("--min-coverage", t.min_coverage,
                 "reject below this share of the surface seen from enough directions (0 = not checked)")
      ->capture_default_str();
  sub.add_option("--threads", a->threads, "worker threads (0 = all cores)")->capture_default_str();
  sub.add_flag("--json", a->json, "print inspection.json instead of one line");
  sub.callback([a] { run_inspect(*a); });
}

}  // namespace objscan::cli
