// A scan as the module holds it: one FrameSource (io/frame_source.h), used
// by one thread at a time (iteration, indexing, info and the commands lock it).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <pybind11/pybind11.h>

#include "objscan/io/frame_source.h"

namespace objscan::python {

struct ScanHandle {
  std::unique_ptr<io::FrameSource> source;
  std::mutex mutex;
  std::size_t position = 0;  // where source's next() reads (FrameSource::seek)
};

// Opens `path` with the ScanSettings options in kwargs (taken out of it);
// TypeError for other keywords (`function` names the caller).
std::shared_ptr<ScanHandle> open_scan(const std::string& path, pybind11::dict kwargs, const char* function);

}  // namespace objscan::python
