#!/usr/bin/env bash
# Set-up (packages, configure, build) and the test suite: GoogleTest unit tests and ctest smoke runs of
# the tunebench program, all but the exhaustive campaign checks labelled "slow" (scripts/run-slow-tests.sh
# runs those; .ci/run runs both). Exits non-zero when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE "slow|timing"
