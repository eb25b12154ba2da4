# The Python module's tests (pytest, Debian's python3-pytest), one ctest test
# per file, run with PYTHONPATH=<build>/python and the built CLI (the tests
# compare the module with it). Skipped with a message without the module.
if(NOT TARGET objscan_python)
  message(STATUS "Python tests skipped: the Python module is not built")
  return()
endif()
execute_process(COMMAND ${OBJSCAN_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_missing
                OUTPUT_QUIET ERROR_QUIET)
if(pytest_missing)
  message(STATUS "Python tests skipped: ${OBJSCAN_PYTHON_EXECUTABLE} has no pytest (python3-pytest)")
  return()
endif()
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test ${python_tests})
  get_filename_component(name ${test} NAME_WE)
  add_test(NAME python_${name}
           COMMAND ${OBJSCAN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
  set_tests_properties(python_${name} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OBJSCAN_BINARY=$<TARGET_FILE:objscan>;OBJSCAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 300)
endforeach()
