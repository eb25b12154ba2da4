// OniStream in a build without OpenNI2: every entry point says so.
#include "objscan/core/error.h"
#include "objscan/io/oni_stream.h"

namespace objscan::io {

namespace {

constexpr const char* kNoOpenNi =
    "objscan was built without OpenNI2 (install libopenni2-dev and rebuild): cameras and .oni files are not "
    "available; record from a scan (--device replay:SCAN) or a synthetic scene (--device synth:tabletop)";

}  // namespace

bool openni_available() { return false; }

std::vector<OniDeviceEntry> list_openni_cameras() { return {}; }

std::unique_ptr<OniStream> OniStream::open_camera(const std::string&, const OniStreamOptions&) {
  throw IoError(kNoOpenNi);
}

std::unique_ptr<OniStream> OniStream::open_file(const std::filesystem::path& file, const OniStreamOptions&) {
  throw_for_file<IoError>(file.string(), "{}", kNoOpenNi);
}

}  // namespace objscan::io
