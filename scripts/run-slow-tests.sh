#!/usr/bin/env bash
# The exhaustive campaign checks (ctest label "slow", tests/CMakeLists.txt) that the README's test command
# leaves out: minutes each. Run by .ci/run after the README's test command, in the same Release build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" -L slow
