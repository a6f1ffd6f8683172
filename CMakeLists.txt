cmake_minimum_required(VERSION 3.25)
project(icedem VERSION 0.1.0 LANGUAGES C CXX)

# Options (one line each).
option(ICEDEM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ICEDEM_NATIVE "Tune for this machine's CPU (-march=native); off for portable binaries" OFF)
option(ICEDEM_WERROR "Treat compiler warnings as errors" OFF)
option(ICEDEM_BUILD_TESTS "Build the GoogleTest suites (default: when top level)" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_BUILD_BENCH "Build the Google Benchmark micro-benchmarks (default: when top level)" ${PROJECT_IS_TOP_LEVEL})
option(ICEDEM_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; docs/fuzzing.md)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies: Debian 12 packages only (scripts/install-deps.sh) ----
find_package(PkgConfig REQUIRED)
# Bullet in double precision: bullet-float64.pc defines BT_USE_DOUBLE_PRECISION.
# The default bullet.pc is single precision; mixing the two is a silent ABI bug.
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# CGAL (header-only; GMP/MPFR for its exact predicates): Delaunay triangulation and Voronoi
# cells of the random ice packing (ice/src/random_packing.cpp).
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)

# ---- warnings and sanitizers, applied to our targets only ----
add_library(icedem_warnings INTERFACE)
target_compile_options(icedem_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${ICEDEM_WERROR}>:-Werror>)
if(ICEDEM_NATIVE)
  target_compile_options(icedem_warnings INTERFACE -march=native)
endif()
if(ICEDEM_SANITIZE)
  # -g1: line tables only (sanitizer reports keep file:line; builds ~20 % faster than -g).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -g1)
  add_link_options(-fsanitize=address,undefined)
  # src/ and tests/ (CLI, TOML/JSON/HDF5 glue, test bodies: template-heavy, not hot) compile
  # at -O1 there: instrumented -O2 took up to 105 s per file, -O1 42 s; the physics libraries
  # ice/, ship/, coupling/ keep -O2, so the sanitized physics runs as fast as before.
  set(ICEDEM_SANITIZE_GLUE_OPTIONS -O1)
endif()
if(ICEDEM_BUILD_FUZZ)
  # Everything is instrumented for coverage (fuzzer-no-link); only fuzz/ links libFuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ICEDEM_BUILD_FUZZ=ON needs clang (libFuzzer), got "
                        "${CMAKE_C_COMPILER_ID}/${CMAKE_CXX_COMPILER_ID}; configure a separate build "
                        "dir with CC=clang CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  if(ICEDEM_SANITIZE)
    message(FATAL_ERROR "ICEDEM_BUILD_FUZZ=ON already adds ASan+UBSan; leave ICEDEM_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(ice)
add_subdirectory(ship)
add_subdirectory(coupling)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/CMakeLists.txt)
  add_subdirectory(src)
endif()

if(ICEDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ICEDEM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(ICEDEM_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
