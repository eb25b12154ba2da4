// Labelled reconstructions for inspection's tests and its calibration
// (calibrate_main.cpp): synthetic scans reconstructed by the fast pipeline
// (good), and the same with faults injected into the trajectory the frames
// are fused at (bad: a jump, slow drift, a segment of frames swapped with
// another), or with foreign geometry in some frames (an arm reaching in:
// "hands fused in"; issue 21's handheld scans do not exist yet).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "objscan/core/trajectory.h"
#include "objscan/tsdf/options.h"

namespace objscan::inspect::testing {

namespace fs = std::filesystem;

struct SynthScan {
  std::string scene = "tabletop";
  std::string path = "orbit";
  std::size_t frames = 90;
  int width = 320, height = 240;
  std::uint64_t seed = 1;
  bool noise = true;  // Carmine noise
  // An arm (a capsule of 4 cm radius from outside the scene to just above
  // the table beside the objects) in frames [first, last] (0-based), fused
  // with the rest: what a hand straightening the object leaves.
  std::optional<std::pair<std::size_t, std::size_t>> arm;
};

// Renders the scan and writes it as a Redwood zip (with its .gt.log).
void write_synth_scan(const fs::path& zip, const SynthScan& scan);

// Runs the fast pipeline on `scan` into `dir`; returns its status word.
std::string reconstruct_into(const fs::path& scan, const fs::path& dir);

enum class Fault { kJump, kDrift, kSwap };
const char* to_string(Fault f);

struct FaultSpec {
  Fault kind = Fault::kJump;
  double at = 0.5;              // jump: where (share of the trajectory); drift: where it starts
  double translation_m = 0.05;  // jump: the offset; drift: the offset reached at the end
  double rotation_deg = 0.0;    // the same, rotation about an axis through the pivot (inspect_cases.cpp: world_offset)
  double segment = 0.15;        // swap: the share of frames in each of the two segments
};

// The trajectory with the fault; `pivot` is the point the rotations turn
// about (the object), `up` the vertical of the world.
Trajectory inject(const Trajectory& trajectory, const FaultSpec& fault, const Eigen::Vector3d& pivot,
                  const Eigen::Vector3d& up);

// The point the cameras look at most closely (least squares over the
// optical axes): the object.
Eigen::Vector3d looked_at(const Trajectory& trajectory);
// The world's vertical: minus the mean of the cameras' image "down" axes
// (the operator holds the camera upright).
Eigen::Vector3d world_up(const Trajectory& trajectory);

// A reconstruction folder whose frames were fused at `trajectory`: report.json
// and frames.csv copied from `good` (the tracker noticed nothing), the
// trajectory (.log and .txt) and mesh.ply fused from `scan` at it. With
// `fused_report`, good's report (whatever its status) becomes that of a
// fusion at known poses instead: status success, every posed frame fused,
// no frames.csv (for a trajectory that did not come from the tracker).
void make_folder_with_trajectory(const fs::path& good, const fs::path& scan, const Trajectory& trajectory,
                                 const fs::path& dir, const tsdf::TsdfOptions& tsdf, bool fused_report = false);

}  // namespace objscan::inspect::testing
