#!/usr/bin/env bash
# The runner under MPI: the Release build in build/ (the README's test command made it) reconfigured with
# -DTUNEBENCH_WITH_MPI=ON (OpenMPI, installed by setup.sh), then cli.run_smoke, which runs
# bench/suites/smoke.toml under `mpiexec -np 2` as well and checks the store equals the one-process
# store (tests/cli/check_run_store.py). Only the program is rebuilt: MPI changes the flags of
# tunebench_cli and the program alone, so the libraries' objects are reused (a separate MPI build
# folder compiled everything again, minutes of CI). build/ stays configured with MPI afterwards;
# `cmake -S . -B build -DTUNEBENCH_WITH_MPI=OFF` switches it back. Run by .ci/run. See docs/runner.md,
# "Distributed runs".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh  # packages, and build/ if it is not there yet
cmake -S . -B build -DTUNEBENCH_WITH_MPI=ON > /dev/null
cmake --build build -j "$(nproc)" --target tunebench
if ! grep -q "mpiexec" build/tests/cli/CTestTestfile.cmake; then
  echo "run-mpi: cli.run_smoke in build does not run mpiexec (was MPI found?)" >&2
  exit 1
fi
ctest --test-dir build --output-on-failure -R '^cli\.run_smoke$'
