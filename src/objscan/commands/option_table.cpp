#include "objscan/commands/option_table.h"

#include <cmath>

#include <fmt/format.h>

namespace objscan::commands {

namespace {

// "fast or hifi", "ransac, fgr or none".
std::string choice_list(std::string_view choices) {
  std::vector<std::string_view> items;
  for (std::size_t begin = 0;;) {
    const std::size_t bar = choices.find('|', begin);
    items.push_back(choices.substr(begin, bar == std::string_view::npos ? std::string_view::npos : bar - begin));
    if (bar == std::string_view::npos) break;
    begin = bar + 1;
  }
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out += (i == 0 ? "" : i + 1 == items.size() ? " or " : ", ") + std::string(items[i]);
  return out;
}

}  // namespace

std::string check_number(std::string_view name, const ValueCheck& check, double value) {
  if (!std::isfinite(value)) return fmt::format("{} must be a finite number (got {})", name, value);
  switch (check.kind) {
    case ValueCheck::kNonNegative:
      if (value < 0) return fmt::format("{} must be >= 0 (got {})", name, value);
      break;
    case ValueCheck::kPositive:
      if (value <= 0) return fmt::format("{} must be > 0 (got {})", name, value);
      break;
    case ValueCheck::kAtLeastOne:
      if (value < 1) return fmt::format("{} must be >= 1 (got {})", name, value);
      break;
    case ValueCheck::kAny:
    case ValueCheck::kOneOf:
      break;
  }
  return {};
}

std::string check_text(std::string_view name, const ValueCheck& check, const std::string& value) {
  if (check.kind != ValueCheck::kOneOf) return {};
  for (std::size_t begin = 0;;) {
    const std::size_t bar = check.choices.find('|', begin);
    if (check.choices.substr(begin, bar == std::string_view::npos ? std::string_view::npos : bar - begin) == value)
      return {};
    if (bar == std::string_view::npos) break;
    begin = bar + 1;
  }
  return fmt::format("{} must be {} (got \"{}\")", name, choice_list(check.choices), value);
}

std::string flag_of(std::string_view name) {
  std::string flag = "--" + std::string(name);
  for (char& c : flag)
    if (c == '_') c = '-';
  return flag;
}

}  // namespace objscan::commands
