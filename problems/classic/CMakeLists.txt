# Classic test functions and constrained engineering benchmarks (docs/classic-problems.md).
add_library(tunebench_classic
  hs071.cpp
  pressure_vessel.cpp
  registration.cpp
  spring.cpp
  unconstrained_functions.cpp
)
target_link_libraries(tunebench_classic PUBLIC tunebench_core)
