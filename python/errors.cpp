// objscan's typed errors (core/error.h) as Python exceptions with the same
// message: objscan.Error, and below it IoError (also an OSError),
// FormatError (also a ValueError) and InvalidArgument (also a ValueError:
// bad options, named in the message).
#include "bindings.h"
#include "objscan/core/error.h"

namespace objscan::python {

namespace {

// A new exception type, set as m.<name>; the reference is kept for the
// process's life (the translator below uses it), so it is never released.
py::handle make_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string full = std::string("objscan.") + name;
  py::object type =
      py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(full.c_str(), doc, bases.ptr(), nullptr));
  if (!type) throw py::error_already_set();
  m.attr(name) = type;
  return type.release();
}

}  // namespace

void register_errors(py::module_& m) {
  const py::object builtins = py::module_::import("builtins");
  static py::handle error = make_exception(m, "Error", py::make_tuple(builtins.attr("Exception")),
                                           "Base of the errors objscan raises on purpose (bad input).");
  static py::handle io_error = make_exception(m, "IoError", py::make_tuple(error, builtins.attr("OSError")),
                                              "A file or folder is missing, unreadable or unwritable.");
  static py::handle format_error = make_exception(m, "FormatError", py::make_tuple(error, builtins.attr("ValueError")),
                                                  "A file exists but its content is not what its format requires.");
  static py::handle invalid = make_exception(m, "InvalidArgument", py::make_tuple(error, builtins.attr("ValueError")),
                                             "A value that cannot be used: an option, intrinsics, sizes.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IoError& e) {
      PyErr_SetString(io_error.ptr(), e.what());
    } catch (const FormatError& e) {
      PyErr_SetString(format_error.ptr(), e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(invalid.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
}

}  // namespace objscan::python
