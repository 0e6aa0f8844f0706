cmake_minimum_required(VERSION 3.16)
project(camimu VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CAMIMU_WERROR "Treat warnings as errors" OFF)
option(CAMIMU_BUILD_TESTS "Build the test suite" ON)
option(CAMIMU_BUILD_BENCH "Build the benchmarks (needs libbenchmark-dev)" OFF)
set(CAMIMU_SANITIZERS "" CACHE STRING "Sanitizers, e.g. address;undefined")
option(CAMIMU_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)
# The fuzz build compiles core and io with other flags than the rest, which one shared
# precompiled header cannot serve: it builds without.
if(CAMIMU_BUILD_FUZZ)
  set(_pch_default OFF)
else()
  set(_pch_default ON)
endif()
option(CAMIMU_PCH "Precompile the third-party headers once for every target (lib/CMakeLists.txt)" ${_pch_default})
# The headers nearly every unit includes (lib/CMakeLists.txt camimu_pch; the tests' adds theirs).
set(CAMIMU_PCH_HEADERS <algorithm> <cmath> <map> <memory> <optional> <string> <vector> <Eigen/Core> <Eigen/Geometry>
  <Eigen/Eigenvalues> <ceres/ceres.h> <fmt/format.h> <yaml-cpp/yaml.h>)
# Unity build: each target's sources compile in batches of 8, so the headers and the Eigen and
# Ceres templates they share are parsed and instantiated once per batch, not once per file. A clean
# build of `camimu` on 2 cores with Ninja (the Makefile's generator): 210 s one file at a time
# without the precompiled header (with Make), 93 s now (docs/performance.md, "Ninth round"). File-local
# names must then differ between the files of a target.
option(CAMIMU_UNITY "Compile each target's sources in batches of 8" ON)
if(CAMIMU_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)  # number formatting (Debian 12 libfmt-dev, fmt 9.1)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)
# Robot recordings (io/recording.hpp): ROS 1 bag chunks are bz2 or lz4, MCAP chunks lz4 or zstd,
# ROS 2 db3 bags are sqlite3. All Debian 12 packages (Makefile DEB_PACKAGES).
find_package(BZip2 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

if(CAMIMU_SANITIZERS)
  list(JOIN CAMIMU_SANITIZERS "," _san)
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer)
  # Under ASan Eigen stops trusting glibc's 16-byte malloc alignment and switches to its own
  # offset-based aligned free, while Debian's (uninstrumented) Ceres keeps plain malloc: a matrix
  # allocated inside Ceres and freed here then breaks. glibc x86-64 malloc is 16-byte aligned with
  # or without ASan, so keep Eigen on plain malloc in both.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=${_san})
endif()

# One function applies warnings (and the shared precompiled header) to every target of ours.
function(camimu_warnings target)
  # CAMIMU_PCH_FROM: the precompiled header a directory's targets reuse (tests/ has its own).
  if(NOT CAMIMU_PCH_FROM)
    set(CAMIMU_PCH_FROM camimu_pch)
  endif()
  # A unit can use the header only when compiled with the definitions it was built with (Ceres's).
  if(CAMIMU_PCH AND TARGET ${CAMIMU_PCH_FROM} AND NOT target STREQUAL CAMIMU_PCH_FROM)
    target_precompile_headers(${target} REUSE_FROM ${CAMIMU_PCH_FROM})
    target_link_libraries(${target} PRIVATE camimu_pch_flags)
  endif()
  # GCC 12 reports false maybe-uninitialized positives inside Eigen fixed-size decompositions.
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-maybe-uninitialized)
  if(CAMIMU_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Version string for --version.
configure_file(lib/camimu/core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/camimu/core/version.hpp @ONLY)

add_subdirectory(lib)
add_subdirectory(app)

if(CAMIMU_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)  # the tests' JSON reader (Debian nlohmann-json3-dev)
  add_subdirectory(tests)
endif()
if(CAMIMU_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# libFuzzer targets (fuzz/, docs/hardening.md): clang only, in their own build dir (`make fuzz`).
if(CAMIMU_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
