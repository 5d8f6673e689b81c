# libFuzzer targets (DAYLIGHT_BUILD_FUZZERS, clang only; the whole tree is then built with
# -fsanitize=fuzzer-no-link,address,undefined, see the top-level CMakeLists.txt). Run one:
#   build-fuzz/tests/fuzz/fuzz_obj -max_total_time=60 tests/fuzz/corpus/obj
# .ci/test runs each for a bounded time and fails on a crash or sanitizer report.
set(DAYLIGHT_FUZZ_TARGETS obj gltf sensors_csv sun_batch transfer_cache materials_table)
foreach(target IN LISTS DAYLIGHT_FUZZ_TARGETS)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE apps::common daylight::warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers)
foreach(target IN LISTS DAYLIGHT_FUZZ_TARGETS)
  add_dependencies(fuzzers fuzz_${target})
endforeach()
