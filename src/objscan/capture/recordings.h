// The recordings mode of the paper ("the recorded videos can be managed in a
// separate mode in the application"), as library calls: the recordings of a
// folder with what their sidecars say, a thumbnail, and the operations the
// window offers (rename, mark good / bad, stationary / handheld, category,
// delete to a trash folder and restore from it). Every operation moves or
// rewrites whole files (sidecars atomically) and never overwrites another
// recording.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "objscan/capture/sidecar.h"
#include "objscan/core/image.h"

namespace objscan::capture {

struct RecordingEntry {
  std::string name;
  std::filesystem::path scan;  // <name>.zip or <name>/
  bool has_sidecar = false;
  RecordingSidecar sidecar;              // what it says (name and defaults without one)
  std::uint64_t size_bytes = 0;          // of the zip or folder
  std::string date;                      // the start time (sidecar), else the file's time
  std::filesystem::path reconstruction;  // <name>.reconstruction/ if it exists
  std::string reconstruction_status;     // its report.json's status (success, partial, lost) or ""
};

class RecordingStore {
 public:
  explicit RecordingStore(std::filesystem::path folder);

  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path trash_folder() const;

  // The finished recordings (a zip or folder with a sidecar, or any Redwood
  // zip), newest first. Partial recordings are not listed.
  std::vector<RecordingEntry> list() const;
  // The same for the trash.
  std::vector<RecordingEntry> list_trash() const;

  // Renames every file of the recording. InvalidArgument if the new name is
  // not valid or taken, IoError if a move fails (the ones done are undone).
  void rename(const std::string& name, const std::string& new_name);
  void set_mark(const std::string& name, const std::string& mark);  // good, bad, none
  void set_mode(const std::string& name, const std::string& mode);  // stationary, handheld, unknown
  void set_category(const std::string& name, const std::string& category);
  // Moves every file of the recording into the trash folder.
  void trash(const std::string& name);
  // Moves it back; InvalidArgument if a recording of that name exists again.
  void restore(const std::string& name);

  // A small colour image of the recording's first frame (width pixels
  // wide); empty if it cannot be read.
  ImageRgb8 thumbnail(const RecordingEntry& entry, int width = 128) const;

 private:
  std::vector<RecordingEntry> list_in(const std::filesystem::path& dir) const;
  RecordingSidecar sidecar_of(const std::string& name) const;
  void write(const RecordingSidecar& s) const;

  std::filesystem::path folder_;
};

// The categories of a dataset catalog (`objscan dataset`, dataset_dir/
// catalog.sqlite), largest first; the recordings mode offers them.
std::vector<std::string> catalog_categories(const std::filesystem::path& dataset_dir);

}  // namespace objscan::capture
