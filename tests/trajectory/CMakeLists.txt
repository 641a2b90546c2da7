add_executable(trajectory_tests
  bspline_test.cpp
  stage1_test.cpp
  stage1_speed_test.cpp
  stage1_derivatives_test.cpp
  poly7_test.cpp
  csv_trajectory_test.cpp
)
target_link_libraries(trajectory_tests PRIVATE tunebench_trajectory GTest::gtest_main)
gtest_discover_tests(trajectory_tests PROPERTIES LABELS unit)
