add_executable(solver_tests
  adapters_test.cpp
  nlopt_start_mapping_test.cpp
  firefly_test.cpp
  pagmo_test.cpp
  pagmo_annealing_budget_test.cpp
  solver_contract_test.cpp
  stage1_epigraph_test.cpp
  stage2_gradient_test.cpp
)
target_link_libraries(solver_tests PRIVATE tunebench_cli GTest::gtest_main)
gtest_discover_tests(solver_tests PROPERTIES LABELS unit)
# The population mirror is checked against pagmo's own populations, so this test includes pagmo.
if(TUNEBENCH_HAVE_PAGMO)
  target_sources(solver_tests PRIVATE pagmo_mirror_test.cpp)
  target_link_libraries(solver_tests PRIVATE Pagmo::pagmo)
endif()
