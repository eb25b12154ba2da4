// The table of objscan's subcommands: name -> summary and the function that
// adds its options and callback to a CLI11 subcommand. One file per entry.
#pragma once

#include <span>
#include <string_view>

#include <CLI/CLI.hpp>

#include "objscan/io/frame_source.h"

namespace objscan::cli {

struct Subcommand {
  std::string_view name;
  std::string_view summary;
  void (*add)(CLI::App& sub);  // adds options and sets sub.callback()
};

// Thrown by a subcommand to end with a given exit code after printing `message`
// (for outcomes that are not errors but must not exit 0, e.g. tracking lost).
struct ExitWith {
  int code;
  std::string message;
};

std::span<const Subcommand> subcommands();

// --stride, --first, --last of info, integrate and reconstruct: which of the
// scan's frames to read (io::FrameSelection; frame_selection.cpp).
struct FrameSelectionArgs {
  std::int64_t stride = 1;
  std::int64_t first = 0, last = 0;  // used only if given
  CLI::Option* first_option = nullptr;
  CLI::Option* last_option = nullptr;
  io::FrameSelection selection() const;
};
void add_frame_selection(CLI::App& sub, FrameSelectionArgs& args);

// The subcommands (each defined in <name>.cpp).
void add_version(CLI::App& sub);
void add_info(CLI::App& sub);
void add_eval(CLI::App& sub);
void add_dataset(CLI::App& sub);
void add_synth(CLI::App& sub);
void add_integrate(CLI::App& sub);
void add_reconstruct(CLI::App& sub);
void add_inspect(CLI::App& sub);
void add_record(CLI::App& sub);

}  // namespace objscan::cli
