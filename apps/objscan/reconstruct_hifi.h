// objscan reconstruct --pipeline hifi: the high-fidelity pipeline
// (hifi/reconstruct.h) with a progress line per stage and a summary.
#pragma once

#include <optional>
#include <string>

#include "objscan/hifi/reconstruct.h"
#include "objscan/io/frame_source.h"

namespace objscan::cli {

// Runs the pipeline on `source` (opened from the scan's path) into `output`.
// Status "partial" (tracking lost, every fragment placed) warns on stderr;
// "lost" (fragments not placed) returns the one-line message for exit code 3.
std::optional<std::string> run_hifi(io::FrameSource& source, const std::string& output,
                                    const hifi::HifiOptions& options, bool json);

}  // namespace objscan::cli
