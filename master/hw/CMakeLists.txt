# The master's hardware: small interfaces (leg drives, potentiometers), their simulated
# implementation, the leg drives as CiA 402 drives on CANopen, six emulated CiA 402
# drives around the simulated platform, and the potentiometers through Linux IIO.
add_library(teleop_master_hw
  src/simulated_platform.cpp
  src/canopen_leg_drives.cpp
  src/canopen_platform_emulator.cpp
  src/can_adc_potentiometers.cpp)
add_library(teleop::master_hw ALIAS teleop_master_hw)
target_compile_features(teleop_master_hw PUBLIC cxx_std_23)
target_include_directories(teleop_master_hw PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_master_hw PUBLIC teleop::kinematics teleop::dynamics teleop::can
  teleop::canopen teleop::canopen_emulator)
# The operator input: its mapping file, the pure mapper of evdev events to driver controls,
# the reader of the evdev devices, the scripted driver playing a scenario's timeline, and the
# 100 Hz driver-controls cycle that makes messages::DriverControls.
target_sources(teleop_master_hw PRIVATE
  src/operator_input_config.cpp src/operator_input_mapper.cpp src/operator_input.cpp
  src/scripted_driver.cpp src/driver_controls_generator.cpp)
target_link_libraries(teleop_master_hw PUBLIC teleop::core teleop::messages teleop::vehicle)
# The potentiometers read through Linux IIO (sysfs), and their configuration block.
target_sources(teleop_master_hw PRIVATE
  src/iio_potentiometers.cpp src/iio_potentiometers_config.cpp)
teleop_set_warnings(teleop_master_hw)
