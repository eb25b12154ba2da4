// The files of a recording in its folder (`objscan record -o FOLDER`):
//
//   <name>.partial/               while it records (and after a crash):
//     rgb/<frame>-<timestamp_us>.jpg, depth/<frame>-<timestamp_us>.png
//                                 (the Redwood layout, io/redwood_format.h;
//                                 frame numbers are the device's), each file
//                                 written whole under a temporary name and
//                                 renamed: a frame is complete when both
//                                 files are there;
//     .lock                       flock()ed by the recording process for as
//                                 long as it records, so that no other
//                                 process takes a live recording for a crashed one
//   <name>.zip or <name>/         when finished (stored zip, or the folder)
//   <name>.recording.json         the sidecar (capture/sidecar.h)
//   <name>.intrinsic.json         the intrinsics, when not the PrimeSense default
//
// A name is never reused: unique_recording_name() skips every name any of
// these (or the trash's) already has, and the partial folder is created with
// a rename that never replaces.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "objscan/capture/disk.h"
#include "objscan/capture/sidecar.h"

namespace objscan::capture {

inline constexpr std::string_view kPartialSuffix = ".partial";
inline constexpr std::string_view kTrashFolder = "trash";

std::filesystem::path partial_path(const std::filesystem::path& folder, std::string_view name);

// Letters, digits, '-', '_' and '.', not starting with '.', at most 100
// characters, and not ending in ".partial".
bool valid_recording_name(std::string_view name);

// True if any file of recording `name` exists in folder (or its trash).
bool recording_name_taken(const std::filesystem::path& folder, std::string_view name);
// `base` if free, else base-2, base-3, ...
std::string unique_recording_name(const std::filesystem::path& folder, const std::string& base);
// "scan-YYYYmmdd-HHMMSS" of the local time now.
std::string timestamped_name();

// flock(LOCK_EX) on <partial>/.lock, released when destroyed (or when the
// process dies, however it dies).
class RecordingLock {
 public:
  // nullopt when another open file (another process's recorder) holds it.
  static std::optional<RecordingLock> try_lock(const std::filesystem::path& partial);
  RecordingLock(RecordingLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  RecordingLock& operator=(RecordingLock&&) = delete;
  RecordingLock(const RecordingLock&) = delete;
  ~RecordingLock();

 private:
  explicit RecordingLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Creates <folder>/<name>.partial with rgb/ and depth/, locked: built under
// a temporary name and renamed into place without replacing anything.
// Throws IoError naming the folder when it cannot, InvalidArgument when the
// name is taken.
RecordingLock create_partial(const std::filesystem::path& folder, std::string_view name);

// The complete frames of a partial folder, in frame order.
struct FrameFiles {
  std::vector<std::string> names;  // "<frame>-<timestamp_us>" of each complete frame
  std::int64_t torn = 0;           // frames with a missing, cut-short or undecodable file
  std::uint64_t bytes = 0;         // bytes of the complete frames' files
  std::int64_t first_frame = 0, last_frame = 0;
  std::int64_t first_timestamp_us = 0, last_timestamp_us = 0;
};
// Lists rgb/ and depth/: a frame is complete when both files are there and
// look whole (a PNG ends with IEND, a JPEG with EOI); the last
// `decode_last` complete frames are decoded too. Leftover temporary files
// and torn frames' files are removed when remove_torn.
FrameFiles complete_frames(const std::filesystem::path& partial, bool remove_torn, int decode_last = 16);

// Ends a recording whose frames are `frames` (sidecar.layout: "zip" or
// "folder"): the sidecar is written first (frames, bytes), then
// <name>.zip is built (io::write_redwood_zip, atomically) and the partial
// folder removed, or the partial folder is renamed <name>. A zip needs room
// for a second copy: where free space (hooks) is short of the frames' bytes
// plus reserve_bytes, it stays a folder and the sidecar says why. Returns
// the recording's path. Throws IoError when it cannot.
std::filesystem::path finish_recording(const std::filesystem::path& folder, RecordingSidecar& sidecar,
                                       const FrameFiles& frames, const RecorderHooks& hooks,
                                       std::uint64_t reserve_bytes);

}  // namespace objscan::capture
