// Keyword arguments to a command's settings by its option table
// (objscan/commands/option_table.h): the same names as the CLI's flags
// ("depth_max" for --depth-max; a Python keyword such as lambda may be
// given as lambda_), the struct's defaults, the table's checks. A value of
// the wrong type is a TypeError naming the option; a bad value an
// objscan.InvalidArgument (a ValueError) with the CLI's message.
#pragma once

#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "objscan/commands/option_table.h"

namespace objscan::python {

inline std::string type_name(py::handle v) { return py::str(py::type::of(v).attr("__name__")).cast<std::string>(); }

template <class V>
V option_value(std::string_view name, py::handle v) {
  const auto wrong = [&](const char* expected) {
    return py::type_error(fmt::format("{} takes {} (got {})", name, expected, type_name(v)));
  };
  if constexpr (std::is_same_v<V, bool>) {
    if (!py::isinstance<py::bool_>(v)) throw wrong("True or False");
    return v.cast<bool>();
  } else if constexpr (std::is_same_v<V, std::string>) {
    return path_string(v, std::string(name).c_str());
  } else if constexpr (std::is_same_v<V, std::vector<double>>) {
    if (py::isinstance<py::str>(v) || !py::isinstance<py::sequence>(v)) throw wrong("a sequence of numbers");
    std::vector<double> out;
    for (py::handle x : v) out.push_back(option_value<double>(name, x));
    return out;
  } else if constexpr (requires { typename V::value_type; }) {  // std::optional
    if (v.is_none()) return V{};
    return V{option_value<typename V::value_type>(name, v)};
  } else if constexpr (std::is_floating_point_v<V>) {
    if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)))
      throw wrong("a number");
    return v.cast<double>();
  } else {
    if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v)) throw wrong("an integer");
    if constexpr (std::is_unsigned_v<V>) {
      if (v.cast<py::int_>() < py::int_(0))
        throw InvalidArgument(fmt::format("{} must be >= 0 (got {})", name, py::str(v).cast<std::string>()));
    }
    return v.cast<V>();
  }
}

// Sets the table's options found in `kwargs` (removing them from it).
template <class S>
void take_options(S& settings, std::span<const commands::Option<S>> table, py::dict& kwargs) {
  const py::dict items = kwargs.attr("copy")();  // kwargs changes below
  for (const std::pair<py::handle, py::handle> item : items) {
    const py::handle key = item.first, value = item.second;
    std::string name = py::str(key).cast<std::string>();
    if (name.size() > 1 && name.back() == '_') name.pop_back();  // lambda_ for lambda
    const commands::Option<S>* row = commands::find_option(table, name);
    if (row == nullptr) continue;
    std::visit(
        [&](auto member) {
          settings.*member = option_value<std::decay_t<decltype(settings.*member)>>(row->name, value);
        },
        row->field);
    PyDict_DelItem(kwargs.ptr(), key.ptr());
  }
}

// TypeError for keyword arguments no table took.
inline void reject_unknown(const char* function, const py::dict& kwargs) {
  if (kwargs.empty()) return;
  const std::string name = py::str(kwargs.begin()->first).cast<std::string>();
  throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, name));
}

// One line per option for a docstring: "  voxel (float = 0.005): voxel size, metres".
template <class S>
std::string options_doc(std::span<const commands::Option<S>> table) {
  const S defaults{};
  std::string out;
  for (const commands::Option<S>& row : table) {
    const std::string value = std::visit(
        [&](auto member) -> std::string {
          const auto& v = defaults.*member;
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, bool>)
            return v ? "bool = True" : "bool = False";
          else if constexpr (std::is_same_v<V, std::string>)
            return fmt::format("str = \"{}\"", v);
          else if constexpr (std::is_same_v<V, std::vector<double>>)
            return "sequence of floats = None";
          else if constexpr (requires { v.has_value(); })
            return std::is_floating_point_v<typename V::value_type> ? "float or None = None" : "int or None = None";
          else if constexpr (std::is_floating_point_v<V>)
            return fmt::format("float = {}", v);
          else
            return fmt::format("int = {}", v);
        },
        row.field);
    out += fmt::format("    {} ({}): {}\n", row.name == "lambda" ? "lambda_" : row.name, value, row.help);
  }
  return out;
}

}  // namespace objscan::python
