# Helpers that give every objscan target the same warnings and options.

function(objscan_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_POSITION_INDEPENDENT_CODE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # -fPIC (for the Python module) without giving up inlining of exported functions.
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  if(OBJSCAN_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(OBJSCAN_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
  if(OBJSCAN_FUZZ)
    # Every library instrumented for libFuzzer's coverage, with ASan and UBSan (fuzz/).
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(OBJSCAN_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# objscan_library(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One library per layer; the target is objscan_<NAME>, aliased objscan::<NAME>.
function(objscan_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target objscan_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(objscan::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  objscan_target_options(${target})
endfunction()

# objscan_test(NAME SOURCES ... DEPS ...): one gtest binary registered with ctest.
function(objscan_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} objscan_testing GTest::gtest GTest::gmock GTest::gtest_main)
  objscan_target_options(${name})
  include(GoogleTest)
  # Paths reach the tests as compile definitions of objscan_testing
  # (testing.h: objscan_binary(), fixtures_dir()), overridable by environment.
  # Each test is labelled with its binary's name (ctest -L io_files_test).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

# objscan_benchmark(NAME SOURCES ... DEPS ...): one Google Benchmark binary.
function(objscan_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  objscan_target_options(${name})
endfunction()
