cmake_minimum_required(VERSION 3.25)
project(tunebench VERSION 0.1.0 DESCRIPTION "Benchmarks of optimizers on simulation-based engineering problems" LANGUAGES CXX)

# Release by default (choice documented in README): benchmark numbers are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)
# CI builds with warnings as errors (scripts/run-tests.sh); off by default so that a newer compiler's
# new warnings do not stop a user's build.
option(TUNEBENCH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (-Werror)" OFF)
if(TUNEBENCH_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
# No source or build paths in the binaries (__FILE__ in asserts, debug info): they are relative. The build
# folder's map comes last: GCC applies the last matching one, and the build folder may be inside the sources.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}/= -ffile-prefix-map=${PROJECT_BINARY_DIR}/=build/)
# No fused multiply-add contraction: a * b + c is rounded twice on every machine and in every SIMD
# lane, so results do not depend on whether the CPU (or -march) has FMA, and the SIMD-batched
# servo simulation equals the scalar one bit for bit (docs/servo-model.md, section 4). Never -ffast-math.
add_compile_options(-ffp-contract=off)
# The instruction set: this machine's by default (the batched servo simulation then has 4 lanes with
# AVX2, 8 with AVX-512); -DTUNEBENCH_NATIVE=OFF builds portable x86-64 binaries (2 lanes, SSE2). Results
# are the same bits either way (no contraction, and the same operations in every lane). Eigen keeps the
# 16-byte alignment the Debian-built libraries were compiled with (cmake/Dependencies.cmake, pagmo).
option(TUNEBENCH_NATIVE "Compile for this machine's CPU (-march=native); OFF: portable x86-64 binaries" ON)
if(TUNEBENCH_NATIVE)
  add_compile_options(-march=native)
  # With AVX-512, GCC 12 warns "'__Y' is used uninitialized" / "may be used uninitialized" inside its
  # own AVX-512 intrinsics (the _mm256_undefined_pd() placeholder of _mm512_extractf64x4_pd and the
  # like, GCC bug 105593, fixed in GCC 13) wherever Eigen's or xsimd's AVX-512 code is inlined: false
  # positives in system headers that -Werror turns into a failed build on such machines. The two
  # warnings are switched off only for that compiler and ISA (builds without AVX-512 keep them).
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -march=native)
  check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }"
                            TUNEBENCH_NATIVE_HAS_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(TUNEBENCH_NATIVE_HAS_AVX512 AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endif()

option(TUNEBENCH_BUILD_TESTS "Build the GoogleTest unit tests and ctest smoke runs" ON)
option(TUNEBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TUNEBENCH_WITH_MPI "tunebench run under mpirun splits the runs over the ranks (OpenMPI, find_package(MPI))" OFF)
option(TUNEBENCH_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang; scripts/run-fuzzers.sh)" OFF)

include(cmake/Dependencies.cmake)
# Headers are included as "core/solver.hpp": the source root when building, include/tunebench installed.
include(GNUInstallDirs)
set(tunebench_public_includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tunebench>)

add_subdirectory(core)
add_subdirectory(problems)
add_subdirectory(solvers)
add_subdirectory(bench)

include(cmake/Install.cmake)

if(TUNEBENCH_BUILD_TESTS AND NOT (TUNEBENCH_HAVE_IPOPT AND TUNEBENCH_HAVE_PAGMO))
  message(WARNING "tunebench: the tests exercise the ipopt and pagmo solvers; they are not built without them")
  set(TUNEBENCH_BUILD_TESTS OFF)
endif()
if(TUNEBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TUNEBENCH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
include(cmake/Warnings.cmake)
