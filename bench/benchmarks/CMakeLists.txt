# Google Benchmark programs: the speed figures quoted in docs/ and in issue notes come from these.
# Run e.g. build/bench/benchmarks/servo_benchmark --benchmark_min_time=1
if(NOT TUNEBENCH_BUILD_BENCHMARKS)
  return()
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/servo_benchmark.cpp)
  add_executable(servo_benchmark servo_benchmark.cpp)
  target_link_libraries(servo_benchmark PRIVATE tunebench_servo benchmark::benchmark)
endif()

# CPU time against measured accuracy for the project's integrators and, when SUNDIALS 6 is installed
# (Debian: libsundials-dev, scripts/setup.sh), CVODE and ARKODE on the same closed loop. SUNDIALS is
# optional: without it the program builds and runs the project's integrators only.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integrator_benchmark.cpp)
  add_executable(integrator_benchmark integrator_benchmark.cpp)
  target_link_libraries(integrator_benchmark PRIVATE tunebench_servo benchmark::benchmark)
  find_package(SUNDIALS 6 CONFIG QUIET)
  set(_tb_sundials_targets SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
  set(_tb_have_sundials ${SUNDIALS_FOUND})
  foreach(_t IN LISTS _tb_sundials_targets)
    if(NOT TARGET ${_t})
      set(_tb_have_sundials FALSE)
    endif()
  endforeach()
  if(_tb_have_sundials)
    target_link_libraries(integrator_benchmark PRIVATE ${_tb_sundials_targets})
    target_compile_definitions(integrator_benchmark PRIVATE TUNEBENCH_HAVE_SUNDIALS=1)
    message(STATUS "integrator_benchmark: SUNDIALS ${SUNDIALS_VERSION} found (CVODE and ARKODE included)")
  else()
    message(STATUS "integrator_benchmark: SUNDIALS 6 not found (built without CVODE and ARKODE)")
  endif()
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/stage1_benchmark.cpp)
  add_executable(stage1_benchmark stage1_benchmark.cpp)
  target_link_libraries(stage1_benchmark PRIVATE tunebench_trajectory benchmark::benchmark)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/batch_benchmark.cpp)
  add_executable(batch_benchmark batch_benchmark.cpp)
  target_link_libraries(batch_benchmark PRIVATE tunebench_cli benchmark::benchmark)
endif()
