# `tunebench run`: suites (suite.hpp), the queue of runs, the run store and its sittings, MPI ranks.
add_library(tunebench_runner
  run_command.cpp
  run_eta.cpp
  run_sitting.cpp
  run_store.cpp
  solver_groups.cpp
  suite.cpp
)
target_link_libraries(tunebench_runner PUBLIC tunebench_common)
# MPI (optional): `tunebench run` under mpirun splits the runs over the ranks (bench/runner/distributed.hpp).
if(TUNEBENCH_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(tunebench_runner PRIVATE distributed_mpi.cpp)
  target_link_libraries(tunebench_runner PUBLIC MPI::MPI_CXX)
else()
  target_sources(tunebench_runner PRIVATE distributed_none.cpp)
endif()
