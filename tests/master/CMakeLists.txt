teleop_add_gtest(master_config_tests SOURCES platform_config_test.cpp platform_hardware_test.cpp
  LIBS teleop::master_controller teleop::test_thesis_platform teleop::test_scratch_dir teleop::test_config_error)
target_compile_definitions(master_config_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml"
  TELEOP_DEFAULT_HARDWARE_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/hardware.yaml")

teleop_add_gtest(master_cli_tests SOURCES kinematics_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json teleop::test_subprocess teleop::test_scratch_dir)
target_compile_definitions(master_cli_tests PRIVATE
  TELEOP_MASTER_BINARY="$<TARGET_FILE:teleop-master>")
add_dependencies(master_cli_tests teleop-master)

teleop_add_gtest(dynamics_cli_tests SOURCES dynamics_cli_test.cpp
  LIBS teleop::master_commands nlohmann_json::nlohmann_json teleop::test_subprocess teleop::test_scratch_dir)
target_compile_definitions(dynamics_cli_tests PRIVATE
  TELEOP_TEST_PLATFORM_YAML="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml"
  TELEOP_MASTER_BINARY="$<TARGET_FILE:teleop-master>")
add_dependencies(dynamics_cli_tests teleop-master)

teleop_add_gtest(master_platform_tests SOURCES platform_acceptance_test.cpp
  LIBS teleop::master_controller teleop::test_scratch_dir)
target_compile_definitions(master_platform_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")

teleop_add_gtest(master_controller_tests
  SOURCES platform_controller_test.cpp platform_controller_kinematics_test.cpp
          platform_safety_test.cpp
  LIBS teleop::master_controller teleop::test_allocation_counter teleop::test_scratch_dir)
target_compile_definitions(master_controller_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml"
  TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

teleop_add_gtest(master_operator_input_tests
  SOURCES operator_input_test.cpp operator_input_mapper_test.cpp scripted_driver_test.cpp
          driver_controls_generator_test.cpp
  LIBS teleop::master_hw teleop::test_allocation_counter teleop::test_scratch_dir teleop::test_config_error)
target_compile_definitions(master_operator_input_tests PRIVATE
  TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The live master (`drive`): its core with a test publisher of vehicle state, and the binary.
# DDS on the loopback profile, one domain per case: 176-182, 211-213, 226, 40-42, 62 and 75.
teleop_add_gtest(master_drive_tests SOURCES drive_test.cpp drive_platform_word_test.cpp
  LIBS teleop::master_lib teleop::dds teleop_test_dds_programs nlohmann_json::nlohmann_json teleop::test_scratch_dir)
target_compile_definitions(master_drive_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml"
  TELEOP_MASTER_BINARY="$<TARGET_FILE:teleop-master>")
add_dependencies(master_drive_tests teleop-master teleop_dds_test_publisher)
teleop_add_gtest(master_drive_loop_tests
  SOURCES drive_loop_test.cpp drive_record_test.cpp drive_end_test.cpp drive_supervisor_test.cpp
  LIBS teleop::master_lib teleop::cueing teleop::test_allocation_counter nlohmann_json::nlohmann_json
       teleop::test_scratch_dir)
target_compile_definitions(master_drive_loop_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")

# The leg drives on CANopen against six emulated CiA 402 drives on the in-process bus, alone
# and around the simulated platform's physics.
teleop_add_gtest(master_canopen_drives_tests
  SOURCES canopen_leg_drives_test.cpp canopen_platform_emulator_test.cpp
          can_adc_potentiometers_test.cpp
  LIBS teleop::master_hw teleop::test_allocation_counter teleop::test_thesis_platform)

# The master's emergency stop, reset, control channel and vehicle watch: the pure parts, and
# the control socket between threads of the test.
teleop_add_gtest(master_estop_tests
  SOURCES operator_stop_test.cpp vehicle_watch_test.cpp control_channel_test.cpp
  LIBS teleop::master_lib teleop::test_scratch_dir)

# teleop-estop as a process: its buttons (a FIFO for the evdev node) and its word on the
# topic. DDS on the loopback profile, domain 183.
teleop_add_gtest(master_estop_station_tests SOURCES estop_station_test.cpp
  LIBS teleop::dds teleop_test_dds_programs teleop::test_scratch_dir)
target_compile_definitions(master_estop_station_tests PRIVATE
  TELEOP_ESTOP_BINARY="$<TARGET_FILE:teleop-estop>")
add_dependencies(master_estop_station_tests teleop-estop)

# The potentiometers through Linux IIO against a fake sysfs tree, and their configuration.
teleop_add_gtest(master_iio_potentiometers_tests
  SOURCES iio_potentiometers_test.cpp iio_potentiometers_config_test.cpp
  LIBS teleop::master_hw teleop::test_allocation_counter teleop::test_scratch_dir teleop::test_config_error)
target_compile_definitions(master_iio_potentiometers_tests PRIVATE
  TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
