add_executable(servo_tests
  plant_test.cpp
  controller_test.cpp
  simulate_test.cpp
  accuracy_test.cpp
  derivatives_test.cpp
  simd_test.cpp
  pack_max_min_test.cpp
  plant_force_balance_test.cpp
  lane_pool_test.cpp
  error_control_test.cpp
  sensors_test.cpp
  report_config_test.cpp
)
target_link_libraries(servo_tests PRIVATE tunebench_servo GTest::gtest_main)
gtest_discover_tests(servo_tests PROPERTIES LABELS unit)
