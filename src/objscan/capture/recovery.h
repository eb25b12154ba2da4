// Finishing recordings a crash, kill -9 or power loss left as
// <name>.partial/ (`objscan record --recover DIR`, and every start of
// `objscan record`): every frame whose two files are whole is kept (a torn
// last frame, lone halves and temporary files are dropped; the last frames
// are decoded to be sure), the sidecar says what happened, and the folder
// becomes <name>.zip (or <name>/) as a clean stop would have made it. A
// partial folder whose lock another process holds is a live recording and
// is left alone.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "objscan/capture/disk.h"

namespace objscan::capture {

struct RecoveryResult {
  std::string name;            // the recording
  bool live = false;           // being recorded by another process: left alone
  bool recovered = false;      // finished into `path`
  std::filesystem::path path;  // the zip or folder (empty if nothing was kept)
  std::int64_t frames = 0;     // complete frames kept
  std::int64_t torn = 0;       // incomplete frames dropped
  std::string message;         // one line for the user
};

struct RecoveryOptions {
  int decode_last = 16;                     // the last N complete frames are decoded, not only checked
  std::uint64_t reserve_bytes = 256 << 20;  // a zip is made only if this much stays free (else a folder)
  std::string app;                          // who recovered it, for the sidecar
};

// Recovers every <name>.partial in `folder` (none: an empty list). Errors
// for one recording go to its message; the others are still recovered.
std::vector<RecoveryResult> recover_recordings(const std::filesystem::path& folder, const RecoveryOptions& options = {},
                                               const RecorderHooks& hooks = {});

}  // namespace objscan::capture
