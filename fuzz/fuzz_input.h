// Shared by the libFuzzer targets (fuzz/*.cpp): the input as a file (the
// parsers read paths, as users' files reach them) and the rule every target
// checks: bad input ends in one of objscan's typed errors (objscan::Error),
// never in a crash, a sanitizer report, a hang or another exception.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "objscan/core/error.h"

namespace objscan::fuzz {

// A per-process scratch folder (several fuzzers may run at once), removed
// at a normal exit (kept after a crash, with the input that caused it).
inline const std::filesystem::path& scratch() {
  struct Folder {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("objscan-fuzz-" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

// Writes the bytes to scratch()/name and returns its path.
inline std::filesystem::path write_input(std::string_view name, const std::uint8_t* data, std::size_t size) {
  const auto path = scratch() / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs one parse; objscan's typed errors are the expected outcome of bad input.
template <typename F>
int expect_typed_errors(F&& parse) {
  try {
    parse();
  } catch (const objscan::Error&) {
  }
  return 0;
}

}  // namespace objscan::fuzz
