// objscan reconstruct --pipeline hifi: the high-fidelity pipeline
// (hifi/reconstruct.h) with a progress line per stage and a summary.
#pragma once

#include <string>

#include "objscan/hifi/reconstruct.h"
#include "objscan/io/frame_source.h"

namespace objscan::cli {

// Runs the pipeline on `source` (opened from the scan's path) into `output`.
void run_hifi(io::FrameSource& source, const std::string& output, const hifi::HifiOptions& options, bool json);

}  // namespace objscan::cli
