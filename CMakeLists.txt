cmake_minimum_required(VERSION 3.22)
project(objscan VERSION 0.1.0 LANGUAGES CXX)

# Default build: optimised with debug info, unless the user names one.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(OBJSCAN_WERROR "Treat warnings as errors (on in CI)" OFF)
option(OBJSCAN_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(OBJSCAN_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(OBJSCAN_BUILD_TESTS "Build the test suite" ON)
option(OBJSCAN_BUILD_BENCH "Build the Google Benchmarks in bench/" ON)
option(OBJSCAN_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ObjscanTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(JPEG REQUIRED)

find_package(nanoflann REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
# libzip via pkg-config: Debian's libzip-config.cmake requires the zipcmp tools.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# The recordings' compressions (io: .klg and .sens zlib, ROS bag bz2 and lz4 chunks).
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

# The Python module links the layer libraries into a shared object: they are
# compiled position-independent (ObjscanTargets.cmake adds
# -fno-semantic-interposition, so -fPIC code inlines as the default -fPIE does).
option(OBJSCAN_PYTHON_MODULE "Build the Python module (python/; needs pybind11-dev, python3-dev, python3-numpy)" ON)
if(OBJSCAN_PYTHON_MODULE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(src/objscan)
add_subdirectory(apps/objscan)
if(OBJSCAN_FUZZ)
  add_subdirectory(fuzz)
endif()
if(OBJSCAN_PYTHON_MODULE)
  add_subdirectory(python)
endif()

if(OBJSCAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OBJSCAN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
