# examples/ against the installed package: install this build into a fresh prefix, configure and build
# examples/ with find_package(tunebench) there, run its program (tests/examples/check_example_project.py).
# Minutes on a busy machine: labelled release_only (scripts/run-sanitizers.sh leaves it out: an ASan build's
# libraries do not link into a program built without ASan).
add_test(NAME examples.installed_package
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_example_project.py
                 --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work
                 --cmake ${CMAKE_COMMAND} --generator ${CMAKE_GENERATOR} --build-type ${CMAKE_BUILD_TYPE})
set_tests_properties(examples.installed_package PROPERTIES LABELS "smoke;release_only" TIMEOUT 1800)
