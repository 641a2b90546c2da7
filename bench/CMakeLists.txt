# The tunebench program. The commands are a library so tests can call them in-process.
add_library(tunebench_cli
  cmd_evaluate.cpp
  child_process.cpp
  cmd_list.cpp
  cmd_paper.cpp
  cmd_simulate.cpp
  cmd_solve.cpp
  number_list.cpp
  interrupt.cpp
  registration.cpp
  paper_report.cpp
  result_json.cpp
  stage1_source.cpp
  table.cpp
)
target_include_directories(tunebench_cli PUBLIC ${PROJECT_SOURCE_DIR})
# The paper command calls scripts/plot_paper.py from the source tree.
target_compile_definitions(tunebench_cli PRIVATE TUNEBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(Threads REQUIRED)  # the interrupt-handling thread
target_link_libraries(tunebench_cli PUBLIC Threads::Threads tunebench_core tunebench_solvers tunebench_classic tunebench_trajectory
  tunebench_servo tunebench_stage2 nlohmann_json::nlohmann_json)

add_executable(tunebench main.cpp)
target_link_libraries(tunebench PRIVATE tunebench_cli CLI11::CLI11)

add_subdirectory(benchmarks)
