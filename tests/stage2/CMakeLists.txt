add_executable(stage2_tests stage2_test.cpp robust_test.cpp plant_variations_test.cpp robust_stability_test.cpp)
target_link_libraries(stage2_tests PRIVATE tunebench_cli GTest::gtest_main)
gtest_discover_tests(stage2_tests PROPERTIES LABELS unit)
