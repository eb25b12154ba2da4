// The small script that drives the window in tests and for the README's
// screenshots (`objscan record --script FILE`): one step per line,
// "<ui frame> <command> [argument]", comments from '#':
//
//   30 space             keys: space (start / stop recording), tab (mode),
//   60 down              up, down (select), p (play back), g, b (good, bad),
//   90 screenshot a.png  m (stationary / handheld), r (reconstruct),
//  120 rename new-name   a (add to the catalog), delete (to the trash),
//  150 wait              t (show the trash), u (restore), escape (quit);
//  200 quit              screenshot FILE, rename NAME, category NAME,
//                        wait (hold the script until recordings and jobs
//                        have finished), quit.
//
// Steps run in order; a step's frame counts UI frames rendered since the
// start, not counting the frames a wait held the script.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace objscan::capture {

struct ScriptStep {
  std::int64_t frame = 0;  // UI frame at which it runs
  std::string command;     // a key name or a command
  std::string argument;    // screenshot's file, rename's or category's name
};

// The known commands and keys.
bool known_script_command(const std::string& command);

// Throws IoError if the file cannot be read, FormatError naming file:line
// for a bad line (unknown command, missing argument, frames going back).
std::vector<ScriptStep> read_ui_script(const std::filesystem::path& file);
std::vector<ScriptStep> parse_ui_script(const std::string& text, const std::string& origin);

}  // namespace objscan::capture
