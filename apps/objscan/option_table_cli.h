// The commands' option tables (objscan/commands/option_table.h) as CLI11
// options: one flag per row, bound to the settings struct, its default shown
// in --help, its value check a CLI11 validator (a bad value is a bad command
// line, exit 2).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <span>
#include <string>
#include <type_traits>

#include <CLI/CLI.hpp>

#include "objscan/commands/option_table.h"

namespace objscan::cli {

// What --help shows of a check, as CLI11's own validators do: "NONNEGATIVE", "{fast,hifi}".
inline std::string check_description(const commands::ValueCheck& check) {
  switch (check.kind) {
    case commands::ValueCheck::kNonNegative:
      return "NONNEGATIVE";
    case commands::ValueCheck::kPositive:
      return "POSITIVE";
    case commands::ValueCheck::kAtLeastOne:
      return ">= 1";
    case commands::ValueCheck::kOneOf: {
      std::string choices(check.choices);
      std::replace(choices.begin(), choices.end(), '|', ',');
      return "{" + choices + "}";
    }
    case commands::ValueCheck::kAny:
      break;
  }
  return {};
}

// The CLI11 validator of a row's check (none for kAny).
template <class S>
CLI::Validator option_validator(const commands::Option<S>& row) {
  const std::string name(row.name);
  const commands::ValueCheck check = row.check;
  const bool text = std::holds_alternative<std::string S::*>(row.field);
  return CLI::Validator(
      [name, check, text](std::string& value) -> std::string {
        if (text) return commands::check_text(name, check, value);
        char* end = nullptr;
        const double v = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0') return {};  // CLI11 reports what is not a number
        return commands::check_number(name, check, v);
      },
      check_description(check), "");
}

template <class S>
void add_table_options(CLI::App& sub, S& settings, std::span<const commands::Option<S>> table) {
  for (const commands::Option<S>& row : table) {
    const std::string flag = commands::flag_of(row.name), help(row.help);
    CLI::Option* opt = std::visit(
        [&](auto member) -> CLI::Option* {
          auto& field = settings.*member;
          using V = std::decay_t<decltype(field)>;
          if constexpr (std::is_same_v<V, bool>) {
            return sub.add_flag(flag, field, help);
          } else if constexpr (std::is_same_v<V, std::vector<double>>) {
            CLI::Option* o = sub.add_option(flag, field, help)->delimiter(',');
            if (row.count != 0) o->expected(static_cast<int>(row.count));
            return o;
          } else if constexpr (requires { field.has_value(); }) {
            using T = typename V::value_type;
            return sub.add_option_function<T>(
                flag, [&field](const T& v) { field = v; }, help);
          } else {
            return sub.add_option(flag, field, help)->capture_default_str();
          }
        },
        row.field);
    if (row.check.kind != commands::ValueCheck::kAny) opt->check(option_validator(row));
  }
}

}  // namespace objscan::cli
