// report.json of a reconstruction (reconstruct.h): what happened, how fast,
// with which options, so that a run can be judged and reproduced.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "objscan/io/frame_source.h"
#include "objscan/pipeline/reconstruct.h"

namespace objscan::pipeline {

// The tracker's options as JSON (every field that changes the result).
nlohmann::json options_json(const ReconstructOptions& options);
// A colour registration as the reports write it: "none", or its camera and offset.
nlohmann::json color_registration_json(const tracking::ColorRegistration& registration);

// A frame selection as the reports write it (the input's "frames"):
// {"stride": k, "first": n or null, "last": n or null}.
nlohmann::json frame_selection_json(const io::FrameSelection& selection);

// A frame the tracker rejected, for the report.
struct Rejection {
  std::int64_t frame = 0;
  tracking::LossReason reason = tracking::LossReason::kNone;
  std::string detail;
};

// A gap as the reports write it (resumed: tracking resumed after it).
nlohmann::json gap_json(const tracking::Gap& gap, bool resumed);

// The whole report: status, frames, loss, gaps, stage medians, throughput,
// mesh, options, version and input.
nlohmann::json make_report(const io::FrameSource& source, const ReconstructOptions& options,
                           const ReconstructResult& result, const std::vector<Rejection>& rejections);

// The median of `v` (0 if empty); v is reordered.
double median(std::vector<double>& v);

}  // namespace objscan::pipeline
