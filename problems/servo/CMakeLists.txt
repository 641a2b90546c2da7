# The hydraulic servo-positioner: plant (docs/servo-model.md, section 1), digital cascade controller (section 2), the
# closed-loop simulation of one cycle with the section-5 metrics, and its JSON/CSV/TOML plumbing.
find_package(Threads REQUIRED)  # servo::LanePool's workers
add_library(tunebench_servo
  controller.cpp
  lane_pool.cpp
  loop_damping.cpp
  plant.cpp
  plant_params.cpp
  sensors.cpp
  servo_config.cpp
  sim_report.cpp
  simulate.cpp
  simulate_batch.cpp
  simulate_derivatives.cpp
)
target_include_directories(tunebench_servo PUBLIC ${tunebench_public_includes})
target_link_libraries(tunebench_servo
  PUBLIC tunebench_trajectory tunebench_core Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus Ceres::ceres
)
# xsimd's headers only: Debian's xsimd target also names the xtl library, which xsimd itself does not need
# (and Debian 12 does not install with it).
target_include_directories(tunebench_servo PRIVATE $<TARGET_PROPERTY:xsimd,INTERFACE_INCLUDE_DIRECTORIES>)
