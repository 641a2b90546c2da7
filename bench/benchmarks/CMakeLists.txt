# Google Benchmark programs: the speed figures quoted in docs/ and in issue notes come from these.
# Run e.g. build/bench/benchmarks/servo_benchmark --benchmark_min_time=1
if(NOT TUNEBENCH_BUILD_BENCHMARKS)
  return()
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/servo_benchmark.cpp)
  add_executable(servo_benchmark servo_benchmark.cpp)
  target_link_libraries(servo_benchmark PRIVATE tunebench_servo benchmark::benchmark)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stage1_benchmark.cpp)
  add_executable(stage1_benchmark stage1_benchmark.cpp)
  target_link_libraries(stage1_benchmark PRIVATE tunebench_trajectory benchmark::benchmark)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/batch_benchmark.cpp)
  add_executable(batch_benchmark batch_benchmark.cpp)
  target_link_libraries(batch_benchmark PRIVATE tunebench_cli benchmark::benchmark)
endif()
