// --stride, --first, --last: the options of every subcommand that reads a
// scan's frames (subcommands.h); io::open_frame_source applies them.
#include "objscan/commands/scan.h"
#include "subcommands.h"

namespace objscan::cli {

io::FrameSelection FrameSelectionArgs::selection() const {
  io::FrameSelection s;
  s.stride = stride;
  if (first_option != nullptr && first_option->count() > 0) s.first = first;
  if (last_option != nullptr && last_option->count() > 0) s.last = last;
  return s;
}

void add_frame_selection(CLI::App& sub, FrameSelectionArgs& a) {
  // The help of commands::ScanSettings' rows (the Python module's open_scan options).
  const auto help = [](std::string_view name) {
    return std::string(commands::find_option(commands::ScanSettings::options(), name)->help);
  };
  sub.add_option("--stride", a.stride, help("stride"))->capture_default_str();
  a.first_option = sub.add_option("--first", a.first, help("first"));
  a.last_option = sub.add_option("--last", a.last, help("last"));
}

}  // namespace objscan::cli
