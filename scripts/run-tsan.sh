#!/usr/bin/env bash
# The lane pool's tests (servo::LanePool: threads that share SIMD lanes) under ThreadSanitizer, in
# build-tsan (RelWithDebInfo at -O2; only the servo tests are built). Any data race reported fails the
# run. Run by .ci/run; about 6 minutes on 2 cores the first time, most of it the build. See
# docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh  # packages (the normal build is not needed here, but setup.sh is the one set-up)
if [ ! -f build-tsan/build.ninja ]; then
  cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTUNEBENCH_BUILD_BENCHMARKS=OFF \
        -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g"
fi
cmake --build build-tsan -j "$(nproc)" --target servo_tests
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" build-tsan/tests/servo/servo_tests --gtest_filter='LanePool.*'
