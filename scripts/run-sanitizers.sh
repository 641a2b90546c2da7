#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer, in its own build folder
# (build-asan, RelWithDebInfo without NDEBUG, so that assert() and the libraries' own checks, e.g.
# xsimd's, are live; benchmarks off). Any sanitizer report fails the run. Run by .ci/run;
# takes about 25 minutes on 2 cores the first time (most of it the build), seconds when nothing changed.
# See docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh  # packages, and the normal build (tests/fuzz and the CLI tests need nothing more)

# EIGEN_*: pagmo2's cmaes crashes under ASan unless Eigen assumes malloc's 16-byte alignment (a known
# pitfall of Debian's pagmo 2.18);
# set for all of tunebench so every translation unit agrees on Eigen's alignment.
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
flags+=" -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
if [ ! -f build-asan/build.ninja ]; then
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUNEBENCH_BUILD_BENCHMARKS=OFF \
        -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g"
fi
cmake --build build-asan -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Left out here: the tests labelled "slow" (run by .ci/run in the Release build) and "release_only" (the smoke suites,
# the paper reproduction, the installed package) and the heaviest numerical tests below, which spend
# minutes under the sanitizers repeating code paths that lighter tests also take (the derivative
# solvers on stage 2: ServoDerivatives.* and AdapterOptima.*; pagmo on stage 2: Pagmo.* on the classic
# problems; the report: cli.report_hand_store; the suites' dry runs: the runner's tests). Together they
# took 844 of the 1334 s of sanitizer test time (CTestCostData.txt of build-asan, 2026-12-19), and CI must
# fit in 90 minutes on machines up to twice as slow as the one they were measured on.
heavy='^(Stage2Gradient\.SlsqpIpoptAndCeresWithExactDerivativesReachFireflysBestWithinOnePercent'
heavy+='|Pagmo\.DeAndCmaesReachTheStageTwoPaperBoxOptimumWithinOnePercent|Pagmo\.StageTwoSmoke'
heavy+='|cli\.report_smoke|cli\.suite_paper_resolves|cli\.suite_study_resolves'
# The lane-sharing suite (36 stage-2 runs, twice) did not finish in its 900 s under the sanitizers; the
# lane pool itself runs here in LanePool.* and under ThreadSanitizer (scripts/run-tsan.sh).
heavy+='|cli\.lane_sharing_same_results)$'
ctest --test-dir build-asan --output-on-failure -j "$(nproc)" -LE "slow|release_only" -E "$heavy"
