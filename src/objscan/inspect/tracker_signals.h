// What the reconstruction said about itself: its report.json (status, the
// frames rejected, gaps, relocalisations; for hifi the tracking losses and
// unplaced fragments) and the fast pipeline's frames.csv (the tracker's
// inliers and residuals per frame, tracking/frame_log.h). A tracker that
// struggled says so here; one that went wrong without noticing does not,
// which is why inspection also measures the result (consistency, ghosting).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace objscan::inspect {

struct TrackerSignals {
  std::string pipeline;                 // "fast", "hifi", or what the report says
  std::string status;                   // the report's: success, partial, lost (or failed)
  std::optional<std::int64_t> lost_at;  // where tracking was lost, if it was
  std::string lost_reason;
  std::size_t frames_read = 0, frames_tracked = 0, frames_rejected = 0;
  double rejected_share = 0.0;  // frames_rejected / frames_read
  std::size_t gaps = 0;         // runs of rejected frames tracking resumed after
  double longest_gap_s = 0.0;
  std::size_t relocalisations = 0;  // gaps closed by relocalisation
  // hifi: tracking losses inside fragments, fragments left unplaced.
  std::size_t tracking_losses = 0, unplaced_fragments = 0;
  // frames.csv (fast pipeline), over the accepted frames after the first:
  bool has_frame_log = false;
  double median_inlier_ratio = 0.0;              // ICP inliers / usable points
  double low_inlier_ratio = 0.0;                 // its 5th percentile
  double median_icp_rmse_mm = 0.0;               // ICP residual
  double high_icp_rmse_mm = 0.0;                 // its 95th percentile
  double max_step_cm = 0.0, max_step_deg = 0.0;  // the largest frame-to-frame motion
};

// Reads the signals from a report.json's content and, if the file exists,
// frames.csv. Throws FormatError naming frames.csv if it is malformed.
TrackerSignals read_tracker_signals(const nlohmann::json& report, const std::filesystem::path& frames_csv);

nlohmann::json to_json(const TrackerSignals& s);

}  // namespace objscan::inspect
