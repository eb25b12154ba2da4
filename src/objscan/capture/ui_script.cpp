#include "objscan/capture/ui_script.h"

#include <algorithm>
#include <array>
#include <sstream>

#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"

namespace objscan::capture {

namespace {

constexpr std::array<const char*, 16> kKeys = {"space", "tab", "up",     "down", "p", "g",      "b",    "m",
                                               "r",     "a",   "delete", "t",    "u", "escape", "wait", "quit"};
constexpr std::array<const char*, 3> kWithArgument = {"screenshot", "rename", "category"};

bool needs_argument(const std::string& c) {
  return std::find(kWithArgument.begin(), kWithArgument.end(), c) != kWithArgument.end();
}

}  // namespace

bool known_script_command(const std::string& c) {
  return needs_argument(c) || std::find(kKeys.begin(), kKeys.end(), c) != kKeys.end();
}

std::vector<ScriptStep> parse_ui_script(const std::string& text, const std::string& origin) {
  std::vector<ScriptStep> out;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    ScriptStep s;
    std::string frame;
    if (!(fields >> frame)) continue;  // blank
    const std::string where = origin + ":" + std::to_string(number);
    try {
      std::size_t used = 0;
      s.frame = std::stoll(frame, &used);
      if (used != frame.size() || s.frame < 0) throw std::invalid_argument(frame);
    } catch (const std::exception&) {
      throw_for_file(where, "\"{}\" is not a UI frame number", frame);
    }
    if (!(fields >> s.command)) throw_for_file(where, "a frame number needs a command after it");
    if (!known_script_command(s.command)) throw_for_file(where, "unknown command \"{}\"", s.command);
    std::getline(fields >> std::ws, s.argument);
    while (!s.argument.empty() && std::isspace(static_cast<unsigned char>(s.argument.back()))) s.argument.pop_back();
    if (needs_argument(s.command) && s.argument.empty()) throw_for_file(where, "{} needs an argument", s.command);
    if (!needs_argument(s.command) && !s.argument.empty())
      throw_for_file(where, "{} takes no argument (got \"{}\")", s.command, s.argument);
    if (!out.empty() && s.frame < out.back().frame)
      throw_for_file(where, "frame {} is before the previous step's {}", s.frame, out.back().frame);
    out.push_back(s);
  }
  return out;
}

std::vector<ScriptStep> read_ui_script(const std::filesystem::path& file) {
  return parse_ui_script(read_file(file), file.string());
}

}  // namespace objscan::capture
