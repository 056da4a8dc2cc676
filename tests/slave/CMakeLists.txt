teleop_add_gtest(slave_tests
  SOURCES safety_supervisor_test.cpp attitude_estimator_test.cpp
  LIBS teleop::slave_lib)
# Its own binary: it replaces the global operator new to count allocations.
teleop_add_gtest(slave_no_allocation_tests
  SOURCES no_allocation_test.cpp
  LIBS teleop::slave_lib teleop::test_allocation_counter)
# The slave's config loader, its CAN layer and 200 Hz cycle against the ECU emulator on the
# in-process bus, in simulated time.
teleop_add_gtest(slave_config_tests
  SOURCES slave_config_test.cpp
  LIBS teleop::slave_lib teleop::core teleop::test_config_error)
target_compile_definitions(slave_config_tests PRIVATE
  TELEOP_SLAVE_YAML="${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml")
teleop_add_gtest(slave_vehicle_tests
  SOURCES slave_vehicle_test.cpp
  LIBS teleop::slave_lib teleop::vehicle_sim teleop::vehicle)
target_compile_definitions(slave_vehicle_tests PRIVATE
  TELEOP_SLAVE_YAML="${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml")
# A fresh command between cycles: at once, within the per-id spacing; the refresh; the IMU.
teleop_add_gtest(slave_command_path_tests
  SOURCES slave_command_path_test.cpp
  LIBS teleop::slave_lib teleop::vehicle_sim teleop::vehicle teleop::test_can_decode)
target_compile_definitions(slave_command_path_tests PRIVATE
  TELEOP_SLAVE_YAML="${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml")
# Its own binary: the allocation counter replaces the global operator new.
teleop_add_gtest(slave_loop_no_allocation_tests
  SOURCES slave_loop_no_allocation_test.cpp
  LIBS teleop::slave_lib teleop::vehicle_sim teleop::vehicle teleop::test_allocation_counter)
target_compile_definitions(slave_loop_no_allocation_tests PRIVATE
  TELEOP_SLAVE_YAML="${PROJECT_SOURCE_DIR}/deploy/config/slave.yaml")
# The real teleop-slave binary over loopback DDS, as a child process.
teleop_add_gtest(slave_dds_tests
  SOURCES slave_dds_test.cpp
  LIBS teleop::dds teleop::messages teleop::test_subprocess teleop::test_dds_domain)
target_compile_definitions(slave_dds_tests PRIVATE
  TELEOP_SLAVE_BINARY="$<TARGET_FILE:teleop-slave>"
  TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(slave_dds_tests teleop-slave)
# The command line's scenario rules: required for the scripted driver and the simulated vehicle,
# optional for a real vehicle (--can IFACE --dds). No DDS participant is created.
add_test(NAME slave.scenario_options
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slave_scenario_options_test.sh
    $<TARGET_FILE:teleop-slave> ${PROJECT_SOURCE_DIR}/deploy/scenarios/slave_drive.yaml)
# teleop-slave --summary through the real binary (its simulated vehicle, no DDS).
teleop_add_gtest(slave_summary_tests
  SOURCES slave_summary_test.cpp
  LIBS teleop::can nlohmann_json::nlohmann_json teleop::test_subprocess teleop::test_scratch_dir
       teleop::test_can_decode)
target_compile_definitions(slave_summary_tests PRIVATE
  TELEOP_SLAVE_BINARY="$<TARGET_FILE:teleop-slave>")
add_dependencies(slave_summary_tests teleop-slave)
