# The project's closed-loop servo simulation against an independent model (servo_reference.py: SciPy's
# DOP853 at rtol 1e-11, written from docs/servo-model.md without the code of problems/servo). The model's
# results are stored in values.json (regenerate: see its header; about a minute), so this test only runs
# `tunebench simulate` for each case of cases.json and compares (check_against_reference.py).
add_test(NAME reference.simulate_matches_independent_model
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_against_reference.py $<TARGET_FILE:tunebench>
                 --cases ${CMAKE_CURRENT_SOURCE_DIR}/cases.json --values ${CMAKE_CURRENT_SOURCE_DIR}/values.json)
set_tests_properties(reference.simulate_matches_independent_model PROPERTIES LABELS smoke TIMEOUT 300)
