# The tunebench program. The commands are a library so tests can call them in-process.
add_library(tunebench_cli
  build_info.cpp
  cmd_evaluate.cpp
  cmd_report.cpp
  cmd_run.cpp
  child_process.cpp
  cmd_list.cpp
  cmd_paper.cpp
  cmd_simulate.cpp
  cmd_solve.cpp
  cmd_verify.cpp
  number_list.cpp
  interrupt.cpp
  cli_main.cpp
  registration.cpp
  report_cost.cpp
  report_ioh.cpp
  report_plot_data.cpp
  report_rank_test.cpp
  report_stats.cpp
  report_stopping.cpp
  report_stopping_tables.cpp
  report_store.cpp
  paper_report.cpp
  result_json.cpp
  run_sitting.cpp
  run_store.cpp
  solver_groups.cpp
  stage1_source.cpp
  suite.cpp
  table.cpp
)
target_include_directories(tunebench_cli PUBLIC ${tunebench_public_includes})
# The paper and report commands run scripts/plot_paper.py and scripts/plot_report.py, compiled in as text
# (python3 -c), so that neither the tunebench program nor a program built on the installed package needs
# the source tree.
foreach(script paper report)
  set(tunebench_script_file plot_${script}.py)
  string(SUBSTRING ${script} 0 1 first)
  string(SUBSTRING ${script} 1 -1 rest)
  string(TOUPPER ${first} first)
  set(tunebench_script_constant k${first}${rest}PlotScript)  # kPaperPlotScript, kReportPlotScript
  file(READ ${PROJECT_SOURCE_DIR}/scripts/plot_${script}.py tunebench_script_text)
  # An edit of the script re-runs CMake (else the program would keep the old text).
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot_${script}.py)
  configure_file(plot_script.hpp.in generated/bench/${script}_plot_script.hpp @ONLY)
endforeach()
# The run manifest records the version, the git revision (at build time: cmake/GitRevision.cmake runs
# at every build and rewrites the header only when the revision changed) and the flags.
add_custom_target(tunebench_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/bench/git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/GitRevision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/bench/git_revision.hpp
  COMMENT "" VERBATIM)
add_dependencies(tunebench_cli tunebench_git_revision)
string(TOUPPER "${CMAKE_BUILD_TYPE}" tunebench_build_type_upper)
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "TUNEBENCH_VERSION=\"${PROJECT_VERSION}\";TUNEBENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";TUNEBENCH_CXX_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${tunebench_build_type_upper}}\"")
find_package(Threads REQUIRED)  # the interrupt-handling thread
find_package(Boost 1.74 REQUIRED)  # Boost.Math's normal distribution (header-only): report_rank_test.cpp
target_link_libraries(tunebench_cli PRIVATE $<BUILD_INTERFACE:Boost::headers>)  # not needed by a user's program
target_link_libraries(tunebench_cli PUBLIC Threads::Threads tunebench_core tunebench_solvers tunebench_classic tunebench_trajectory
  tunebench_servo tunebench_stage2 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)

# MPI (optional): `tunebench run` under mpirun splits the runs over the ranks (bench/distributed.hpp).
if(TUNEBENCH_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(tunebench_cli PRIVATE distributed_mpi.cpp)
  target_link_libraries(tunebench_cli PUBLIC MPI::MPI_CXX)
else()
  target_sources(tunebench_cli PRIVATE distributed_none.cpp)
endif()

# CLI11 is header-only and used in cli_main.cpp alone: not a dependency of the installed package.
target_link_libraries(tunebench_cli PRIVATE $<BUILD_INTERFACE:CLI11::CLI11>)
target_include_directories(tunebench_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_executable(tunebench program_main.cpp)
target_link_libraries(tunebench PRIVATE tunebench_cli)

add_subdirectory(benchmarks)
