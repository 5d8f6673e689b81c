cmake_minimum_required(VERSION 3.25)
project(daylight VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Physical daylight simulation with real-time spherical-harmonics lighting")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DAYLIGHT_BUILD_GL "Build the OpenGL renderer (render::gl) and the programs that use it" ON)
option(DAYLIGHT_BUILD_TESTS "Build the test suite" ON)
option(DAYLIGHT_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(DAYLIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DAYLIGHT_WERROR "Treat warnings as errors (on in CI)" OFF)
option(DAYLIGHT_BUILD_FUZZERS "Build the libFuzzer targets of the file readers (clang only; instruments the whole tree)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
if(DAYLIGHT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DAYLIGHT_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang (Debian: clang, libclang-rt-14-dev)")
  endif()
  # Coverage instrumentation and sanitizers for every library the readers use; the fuzz targets link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
include(DaylightWarnings)
include(DaylightDependencies)
include(DaylightLibrary)

set(DAYLIGHT_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(DAYLIGHT_REFERENCES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/references")

add_subdirectory(daylight)
add_subdirectory(render)
add_subdirectory(apps)

if(DAYLIGHT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(DAYLIGHT_BUILD_TESTS)
  enable_testing()
  include(DaylightTest)
  add_subdirectory(tests)
endif()
