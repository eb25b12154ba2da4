# libFuzzer targets for every parser of users' files (README, "Fuzzing").
# Built only with -DOBJSCAN_FUZZ=ON and clang (scripts/fuzz.sh, `make fuzz`):
# the whole project is then compiled with -fsanitize=fuzzer-no-link,
# address and undefined (ObjscanTargets.cmake), and each target links
# libFuzzer. Seed corpora: tests/fuzz/<target>/ (fixtures of the tests).
set(fuzz_deps
  png=objscan::io jpeg=objscan::io ply=objscan::io trajectory=objscan::io intrinsics=objscan::io
  redwood_zip=objscan::io bag=objscan::io klg=objscan::io sens=objscan::io
  pose_graph=objscan::posegraph catalog=objscan::dataset)
foreach(entry ${fuzz_deps})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 dep)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${dep})
  objscan_target_options(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
