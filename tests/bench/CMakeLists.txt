# Benchmarks: one executable per topic.
teleop_add_benchmark(dds_bench SOURCES dds_bench.cpp LIBS teleop::dds teleop::idl fastrtps Threads::Threads)
teleop_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp LIBS teleop::kinematics teleop::master_lib
  teleop::test_allocation_counter)
teleop_add_benchmark(dynamics_bench SOURCES dynamics_bench.cpp LIBS teleop::dynamics teleop::master_lib
  teleop::test_allocation_counter)
teleop_add_benchmark(platform_bench SOURCES platform_bench.cpp LIBS teleop::master_lib)
target_compile_definitions(platform_bench PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
# Not a Google Benchmark: runs the real 1 kHz loop for a while and prints its timing.
add_executable(platform_loop_bench platform_loop_bench.cpp)
target_link_libraries(platform_loop_bench PRIVATE teleop::master_lib)
target_compile_definitions(platform_loop_bench PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
teleop_set_warnings(platform_loop_bench)
