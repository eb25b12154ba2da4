// --stride, --first, --last: the options of every subcommand that reads a
// scan's frames (subcommands.h); io::open_frame_source applies them.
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
  sub.add_option("--stride", a.stride,
                 "read every K-th frame of those selected, starting with the first (frames keep their own numbers)")
      ->capture_default_str();
  a.first_option = sub.add_option("--first", a.first, "first frame to read: the scan's own frame number, inclusive");
  a.last_option = sub.add_option("--last", a.last, "last frame to read: the scan's own frame number, inclusive");
}

}  // namespace objscan::cli
