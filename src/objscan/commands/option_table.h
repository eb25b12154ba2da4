// A command's options as a table, one row per option: its name (the Python
// keyword; the CLI flag is "--" and the name with '-' for '_'), its help,
// the field of the command's settings struct it sets (whose initialiser is
// the default) and the check of its value. apps/objscan registers the rows
// as CLI11 options and the Python module as keyword arguments, so both
// have the same names, defaults and checks from one definition.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "objscan/core/error.h"

namespace objscan::commands {

// What values an option takes (checked before the options' own check()).
struct ValueCheck {
  enum Kind { kAny, kNonNegative, kPositive, kAtLeastOne, kOneOf };
  Kind kind = kAny;
  std::string_view choices = {};  // kOneOf: "fast|hifi"
};
inline constexpr ValueCheck kNonNegative{ValueCheck::kNonNegative};
inline constexpr ValueCheck kPositive{ValueCheck::kPositive};
inline constexpr ValueCheck kAtLeastOne{ValueCheck::kAtLeastOne};
constexpr ValueCheck one_of(std::string_view choices) { return {ValueCheck::kOneOf, choices}; }

// The message for a value that fails `check`, or "" if it passes:
// "voxel must be > 0 (got -1)", "pipeline must be fast or hifi (got \"x\")".
std::string check_number(std::string_view name, const ValueCheck& check, double value);
std::string check_text(std::string_view name, const ValueCheck& check, const std::string& value);

// One alternative serves both sizes and 64-bit counts (the same type here).
static_assert(std::is_same_v<std::size_t, std::uint64_t>);

template <class S>
using FieldPtr = std::variant<bool S::*, int S::*, std::int64_t S::*, std::uint64_t S::*, double S::*, std::string S::*,
                              std::optional<std::int64_t> S::*, std::optional<double> S::*, std::vector<double> S::*>;

template <class S>
struct Option {
  std::string_view name;  // "depth_max" (CLI --depth-max)
  std::string_view help;
  FieldPtr<S> field;
  ValueCheck check = {};
  std::size_t count = 0;  // vector fields: the number of values (0 = any)
};

// "--depth-max" for "depth_max".
std::string flag_of(std::string_view name);

// The first failing row's message for the current values of `s`, or "".
template <class S>
std::string first_bad_value(const S& s, std::span<const Option<S>> table) {
  for (const Option<S>& o : table) {
    std::string msg = std::visit(
        [&](auto member) -> std::string {
          const auto& v = s.*member;
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, bool>) {
            return {};
          } else if constexpr (std::is_same_v<V, std::string>) {
            return check_text(o.name, o.check, v);
          } else if constexpr (std::is_same_v<V, std::vector<double>>) {
            if (o.count != 0 && !v.empty() && v.size() != o.count)
              return std::string(o.name) + " takes " + std::to_string(o.count) + " numbers";
            for (double x : v)
              if (std::string m = check_number(o.name, o.check, x); !m.empty()) return m;
            return {};
          } else if constexpr (requires { v.has_value(); }) {
            return v ? check_number(o.name, o.check, static_cast<double>(*v)) : std::string();
          } else {
            return check_number(o.name, o.check, static_cast<double>(v));
          }
        },
        o.field);
    if (!msg.empty()) return msg;
  }
  return {};
}

// Throws InvalidArgument with the first failing row's message.
template <class S>
void check_values(const S& s, std::span<const Option<S>> table) {
  if (std::string msg = first_bad_value(s, table); !msg.empty()) throw InvalidArgument(msg);
}

// The row named `name`, or null.
template <class S>
const Option<S>* find_option(std::span<const Option<S>> table, std::string_view name) {
  for (const Option<S>& o : table)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace objscan::commands
