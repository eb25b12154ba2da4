# The Python module `objscan` (pybind11 from Debian): a thin layer over the
# public headers (objscan/commands/ for the commands and their option tables).
# Built into <build>/python, so `PYTHONPATH=build/python python3 -c "import
# objscan"` works; installed into a virtual environment or site-packages with
#   cmake --install build --component python --prefix "$VIRTUAL_ENV"
# Debian's /usr/bin/python3 (where python3-numpy lives) is the interpreter
# unless OBJSCAN_PYTHON names another; without pybind11 or NumPy the module is
# skipped with a message.
if(OBJSCAN_SANITIZE)
  message(STATUS "Python module skipped: a module built with AddressSanitizer cannot load into Python")
  return()
endif()
set(OBJSCAN_PYTHON "" CACHE FILEPATH "Python 3 for the objscan module (default: /usr/bin/python3)")
if(OBJSCAN_PYTHON)
  set(Python_EXECUTABLE ${OBJSCAN_PYTHON})
elseif(EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module skipped: needs Python 3 headers and pybind11 (python3-dev pybind11-dev)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(numpy_missing)
  message(STATUS "Python module skipped: ${Python_EXECUTABLE} has no NumPy (python3-numpy)")
  return()
endif()

pybind11_add_module(objscan_python MODULE
  module.cpp errors.cpp json.cpp scan.cpp geometry.cpp run.cpp evaluate.cpp)
set_target_properties(objscan_python PROPERTIES OUTPUT_NAME objscan LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(objscan_python PRIVATE objscan::commands objscan::io objscan::eval fmt::fmt)
objscan_target_options(objscan_python)
set(OBJSCAN_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")

# site-packages relative to an install prefix (a venv's layout).
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', {'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE site_packages OUTPUT_STRIP_TRAILING_WHITESPACE)
set(OBJSCAN_PYTHON_INSTALL_DIR ${site_packages} CACHE STRING "where `cmake --install --component python` puts the module")
install(TARGETS objscan_python LIBRARY DESTINATION ${OBJSCAN_PYTHON_INSTALL_DIR} COMPONENT python)
message(STATUS "Python module: ${Python_EXECUTABLE} (installs into <prefix>/${OBJSCAN_PYTHON_INSTALL_DIR})")
