// Options of `objscan inspect` (inspect.h): what is measured, how, and the
// limits of the verdict.
#pragma once

#include <cstddef>
#include <string>

#include "objscan/inspect/consistency_profile.h"
#include "objscan/inspect/coverage.h"
#include "objscan/inspect/ghosting.h"
#include "objscan/inspect/thumbnail.h"

namespace objscan::inspect {

// The limits of the verdict (verdict.h). The defaults are calibrated on
// labelled cases (docs/inspection.md; tests/inspect/calibrate_main.cpp):
// synthetic scans with injected faults and real reconstructions of 7-Scenes
// and ICL-NUIM, good and with perturbed poses. Each is the most lenient
// limit that keeps every good calibration case 25% (of its distance from
// perfect) inside it; the worst good cases were 7-Scenes' ground truth
// (within 0.9505, window 0.8565, ghosting 0.0697: a kitchen's cabinets are
// parallel sheets a few cm apart). Calibration cases: 17/17 good accepted,
// 41/42 bad rejected; held out: 15/15 and 35/36 (docs/inspection.md).
struct VerdictThresholds {
  double min_within = 0.938;           // share of the measured depth within tolerance of the model
  double min_window_within = 0.821;    // the same in the worst window of consecutive frames
  double max_ghosting = 0.087;         // share of the surface with a second, parallel sheet beside it
  double max_rejected_share = 0.3;     // share of the frames the tracker rejected (not fitted: no case had any)
  double min_largest_component = 0.5;  // area share of the largest connected piece of the mesh
  // In an object's region (region.h), pieces of 1% of the area or more
  // beyond the first (the object on its support is one): an arm reaching
  // in, a ghost fragment. Not checked without a region (a room). -1: never.
  int max_extra_pieces = 0;
  double min_coverage = 0.0;  // share seen from enough directions (0: not checked)

  // Throws InvalidArgument naming the field.
  void check() const;
};

struct InspectOptions {
  ProfileOptions consistency;       // the model against the frames (needs the scan)
  bool measure_consistency = true;  // false: without the scan (the verdict then rests on the rest)
  // The mesh measures and the thumbnail look at the object's region
  // (region.h): this times the cameras' median distance from the point
  // their axes meet; 0: the whole mesh (as where the axes do not meet).
  double region_factor = 0.75;
  std::size_t surface_samples = 20000;  // mesh vertices sampled for ghosting, coverage and the view
  GhostingOptions ghosting;
  CoverageOptions coverage;
  double min_component_share = 0.01;  // a component with this share of the area is significant
  bool write_thumbnail = true;        // OUT/thumbnail.png
  ThumbnailOptions thumbnail;
  VerdictThresholds thresholds;
  std::string version = "unknown";  // objscan's version, for inspection.json

  // Throws InvalidArgument naming the field (nested options included).
  void check() const;
};

}  // namespace objscan::inspect
