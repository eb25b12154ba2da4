// Consistency of the model with the frames, by time: eval's self-consistency
// (eval/consistency.h: the frames fused at their poses, each measured
// frame's depth against that fused surface) over a subset of the frames,
// then windows of consecutive measured frames, so that a jump, a late
// drift or a misplaced segment is located: the worst window names its frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/core/trajectory.h"
#include "objscan/eval/consistency.h"
#include "objscan/io/frame_source.h"

namespace objscan::inspect {

// The defaults inspection measures with: fusion at 1 cm voxels, 4 cm band
// (coarser than the reconstruction: the measure is millimetres of depth
// against a surface that many frames agree on), every other read frame
// measured at every 4th pixel, the share within 1 cm reported, or within
// three times the sensor's depth noise where that is more (structured
// light: 1.5 mm z^2, so beyond 1.5 m), so that a far wall's noise is not
// taken for a fault.
eval::ConsistencyOptions default_consistency_options();

struct ProfileOptions {
  eval::ConsistencyOptions consistency = default_consistency_options();
  // Frames read: every k-th of the reconstruction's, k chosen so that at
  // most this many are (0: all). Decoding is most of the cost.
  std::size_t max_frames = 100;
  double window_share = 0.1;   // a window spans this share of the measured frames
  std::size_t min_window = 3;  // and at least this many

  // Throws InvalidArgument naming the field.
  void check() const;
};

// A run of consecutive measured frames.
struct ConsistencyWindow {
  std::int64_t first_index = 0, last_index = 0;  // frame numbers
  std::size_t frames = 0;
  double within = 0.0;    // share of their points within within_m (points weighted)
  double median_m = 0.0;  // median of their frames' medians
};

struct ConsistencyProfile {
  eval::Consistency consistency;           // over all measured frames (and per frame)
  double within_m = 0.0;                   // the distance `within` counts
  std::size_t stride = 1;                  // every k-th of the reconstruction's frames was read
  ConsistencyWindow worst;                 // the window of lowest `within`
  std::vector<ConsistencyWindow> windows;  // consecutive, not overlapping (for plots and reports)
  double seconds = 0.0;                    // wall time
};

// The stride for a scan of `frames` frames (frame_count(); nullopt: unknown -> 1).
std::size_t profile_stride(std::optional<std::size_t> frames, const ProfileOptions& options);

// Measures `source` (opened with the stride already applied) against `trajectory`.
ConsistencyProfile measure_profile(io::FrameSource& source, const Trajectory& trajectory, std::size_t stride,
                                   const ProfileOptions& options);

nlohmann::json to_json(const ConsistencyProfile& p);

}  // namespace objscan::inspect
