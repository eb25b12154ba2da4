// The tracker's own signals per frame (what validation judged), as CSV rows:
// reconstruct writes them to frames.csv next to the report, so that a run's
// tracking can be examined frame by frame (inliers, overlap, residuals,
// motion, the verdict) without rerunning it.
#pragma once

#include <string>

#include "objscan/tracking/tracker.h"

namespace objscan::tracking {

// The CSV header line (with its newline).
const std::string& frame_log_header();
// Appends the row of one frame (with its newline) to out.
void append_frame_log_row(const FrameReport& report, std::string& out);

}  // namespace objscan::tracking
