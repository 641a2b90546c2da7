# Unit tests are GoogleTest programs discovered by ctest; smoke benchmarks of the CLI are plain ctest tests.
# Labels: every GoogleTest test is "unit" (gtest_discover_tests), every run of a program "smoke" (the end
# of cli/CMakeLists.txt gives it to each test there without a label). Two more labels:
# - "release_only": too slow under the sanitizers (LABELS "smoke;release_only"); the README's test command
#   runs it, scripts/run-sanitizers.sh leaves it out (ctest -LE "slow|release_only").
# - "slow": the exhaustive campaign checks (LABELS "smoke;slow"), minutes each; the README's test command
#   (scripts/run-tests.sh, ctest -LE slow) leaves them out so that it takes under 3 minutes on 2 cores;
#   .ci/run runs them after it (scripts/run-slow-tests.sh, ctest -L slow).
# - "timing": checks of wall-time estimates that do not yet pass reliably on this machine; run by hand
#   (ctest -L timing), left out by the README's test command and .ci/run.
add_subdirectory(core)
add_subdirectory(trajectory)
add_subdirectory(servo)
add_subdirectory(classic)
add_subdirectory(solvers)
add_subdirectory(cli)
add_subdirectory(stage2)
add_subdirectory(sampled_loop)
add_subdirectory(runner)
add_subdirectory(report)
add_subdirectory(examples)
add_subdirectory(architecture)
add_subdirectory(reference)
