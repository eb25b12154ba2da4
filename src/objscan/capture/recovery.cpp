#include "objscan/capture/recovery.h"

#include <algorithm>

#include <fmt/format.h>

#include "objscan/capture/recording_folder.h"
#include "objscan/capture/sidecar.h"
#include "objscan/core/error.h"

namespace objscan::capture {

namespace fs = std::filesystem;

namespace {

RecoveryResult recover_one(const fs::path& folder, const std::string& name, const RecoveryOptions& options,
                           const RecorderHooks& hooks) {
  RecoveryResult r;
  r.name = name;
  const fs::path partial = partial_path(folder, name);
  std::optional<RecordingLock> lock = RecordingLock::try_lock(partial);
  if (!lock) {
    r.live = true;
    r.message = fmt::format("{}: being recorded by another process, left alone", name);
    return r;
  }
  const fs::path sidecar_file = sidecar_path(folder, name);
  RecordingSidecar s;
  std::error_code ec;
  if (fs::is_regular_file(sidecar_file, ec)) {
    s = read_sidecar(sidecar_file);
  } else {  // the sidecar was never written: the frames still make a scan
    s.name = name;
    s.device.camera_origin = "unknown (the recording's sidecar was lost)";
  }
  const std::int64_t expected = s.frames;
  const FrameFiles frames = complete_frames(partial, /*remove_torn=*/true, options.decode_last);
  s.state = "recovered";
  s.torn_frames = frames.torn;
  if (s.stop_reason.empty()) s.stop_reason = "crash";
  s.stop_detail = fmt::format("recovered by {}: {} complete frames kept, {} incomplete dropped",
                              options.app.empty() ? "objscan" : options.app, frames.names.size(), frames.torn);
  if (!s.app.empty() && !options.app.empty() && s.app != options.app) s.stop_detail += " (recorded by " + s.app + ")";
  RecorderHooks h = hooks;
  if (!h.free_bytes) h.free_bytes = [](const fs::path& p) { return free_bytes(p); };
  r.path = finish_recording(folder, s, frames, h, options.reserve_bytes);
  r.recovered = !r.path.empty();
  r.frames = static_cast<std::int64_t>(frames.names.size());
  r.torn = frames.torn;
  r.message = r.recovered ? fmt::format(
                                "{}: recovered {} frames into {} ({} incomplete dropped; the sidecar "
                                "counted {} when last written)",
                                name, r.frames, r.path.string(), r.torn, expected)
                          : fmt::format("{}: no complete frame, nothing to recover (removed)", name);
  return r;
}

}  // namespace

std::vector<RecoveryResult> recover_recordings(const fs::path& folder, const RecoveryOptions& options,
                                               const RecorderHooks& hooks) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (it->is_directory(ec) && file.ends_with(kPartialSuffix) && file.front() != '.')
      names.push_back(file.substr(0, file.size() - kPartialSuffix.size()));
  }
  if (ec && fs::exists(folder)) throw_for_file<IoError>(folder.string(), "cannot list: {}", ec.message());
  std::sort(names.begin(), names.end());
  std::vector<RecoveryResult> out;
  for (const std::string& name : names) {
    try {
      out.push_back(recover_one(folder, name, options, hooks));
    } catch (const Error& e) {
      RecoveryResult r;
      r.name = name;
      r.message = fmt::format("{}: not recovered: {}", name, e.what());
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace objscan::capture
