# Benchmarks: one executable per topic.
teleop_add_benchmark(dds_bench SOURCES dds_bench.cpp
  LIBS teleop::core teleop::dds teleop::dds_wire teleop::idl fastrtps Threads::Threads)
teleop_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp LIBS teleop::kinematics
  teleop::test_thesis_platform teleop::test_allocation_counter)
teleop_add_benchmark(dynamics_bench SOURCES dynamics_bench.cpp LIBS teleop::dynamics teleop::master_controller
  teleop::test_allocation_counter)
teleop_add_benchmark(platform_bench SOURCES platform_bench.cpp LIBS teleop::master_controller)
target_compile_definitions(platform_bench PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
# Not a Google Benchmark: runs the real 1 kHz loop for a while and prints its timing.
add_executable(platform_loop_bench platform_loop_bench.cpp)
target_link_libraries(platform_loop_bench PRIVATE teleop::master_controller)
target_compile_definitions(platform_loop_bench PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
teleop_set_warnings(platform_loop_bench)
# Not a Google Benchmark: the end-to-end latencies (operator input -> CAN frame, IMU
# frame -> platform pose setpoint) next to a bare Fast DDS ping-pong, in two processes (it
# starts itself again as the vehicle side), with the slave's real DDS link and the master's
# drive loop.
add_executable(e2e_latency_bench e2e_latency_bench.cpp)
target_link_libraries(e2e_latency_bench PRIVATE teleop::master_lib teleop::slave_dds teleop::cueing
  teleop::slave_lib teleop::vehicle_sim teleop::vehicle teleop::can teleop::core teleop::dds
  teleop::idl teleop::test_subprocess fastrtps Threads::Threads)
target_compile_definitions(e2e_latency_bench PRIVATE
  TELEOP_E2E_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/e2e_latency_scenario.yaml")
teleop_set_warnings(e2e_latency_bench)
if(TELEOP_BUILD_TESTS)
  # A smoke run, not a speed test: every matched sample's stages are non-negative, every cycle
  # that used a vehicle state traces back to one IMU frame, and enough samples match. On a
  # domain from the allocator (tests/support/dds_domains.sh), held by the exec'd bench.
  add_test(NAME e2e_latency_bench_smoke
    COMMAND bash -c "source \"$0\" && teleop_reserve_dds_domain domain && exec \"$1\" --samples 200 --bare-round-trips 200 --domain \"$domain\" --check"
      ${PROJECT_SOURCE_DIR}/tests/support/dds_domains.sh $<TARGET_FILE:e2e_latency_bench>)
  set_tests_properties(e2e_latency_bench_smoke PROPERTIES TIMEOUT 120)
endif()
# Not a Google Benchmark: the cost of DDS Security (one-way latency off / sign-only /
# encrypted, discovery time), with site PKIs made by deploy/security/teleop-pki.sh.
add_executable(security_bench security_bench.cpp)
target_link_libraries(security_bench PRIVATE teleop::core teleop::dds teleop_test_dds_programs
  fastrtps Threads::Threads)
target_compile_definitions(security_bench PRIVATE
  TELEOP_PKI_TOOL="${PROJECT_SOURCE_DIR}/deploy/security/teleop-pki.sh")
teleop_set_warnings(security_bench)
