// The objscan Python module's pieces (one file each), and what they share:
// objscan's errors as Python exceptions, JSON reports as dicts, options
// from keyword arguments by the commands' option tables.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace objscan::python {

namespace py = pybind11;

void register_errors(py::module_& m);
void register_geometry(py::module_& m);
void register_scan(py::module_& m);
void register_run(py::module_& m);
void register_evaluate(py::module_& m);

// A JSON value as Python objects (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& j);

// A path argument: str or os.PathLike, as a string. TypeError otherwise.
std::string path_string(py::handle value, const char* what);

}  // namespace objscan::python
