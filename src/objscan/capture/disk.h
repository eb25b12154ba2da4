// The recorder's disk: whole-file writes (a temporary name, renamed into
// place, so a file under its final name is always complete) and free space.
// Both are std::functions in RecorderHooks so that tests can inject a slow
// or failing disk.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string_view>

namespace objscan::capture {

// Writes `bytes` as `file`: "<file>.tmp" written and fdatasync'ed, then
// renamed. Throws IoError naming the file (e.g. "No space left on device");
// nothing is left under either name then.
void write_whole_file(const std::filesystem::path& file, std::string_view bytes);
// Bytes free for this user on the file system holding `path` (statvfs).
// Throws IoError naming the path.
std::uint64_t free_bytes(const std::filesystem::path& path);

using WriteFile = std::function<void(const std::filesystem::path&, std::string_view)>;
using FreeBytes = std::function<std::uint64_t(const std::filesystem::path&)>;

// What the recorder writes with and measures free space with.
struct RecorderHooks {
  WriteFile write_file;  // empty: write_whole_file
  FreeBytes free_bytes;  // empty: free_bytes()
};

// Whether `name` ends in ".tmp" (a write the crash cut short).
bool is_temporary_file(std::string_view name);

}  // namespace objscan::capture
