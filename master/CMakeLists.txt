add_subdirectory(hw)

# The master: a library with everything but main() (so tests reach it), and the executable.
add_library(teleop_master_lib
  src/analyze_command.cpp
  src/control_channel.cpp
  src/dds_link.cpp
  src/drive_command.cpp
  src/drive_loop.cpp
  src/drive_record.cpp
  src/drive_summary.cpp
  src/drive_supervisor.cpp
  src/dynamics_command.cpp
  src/dynamics_model.cpp
  src/estop_publisher.cpp
  src/gnuplot.cpp
  src/json_lines.cpp
  src/kinematics_commands.cpp
  src/operator_publisher.cpp
  src/operator_stop.cpp
  src/platform_config.cpp
  src/platform_hardware.cpp
  src/platform_controller.cpp
  src/platform_safety.cpp
  src/platform_rig.cpp
  src/platform_run.cpp
  src/platform_setup.cpp
  src/platform_word.cpp
  src/vehicle_watch.cpp)
add_library(teleop::master_lib ALIAS teleop_master_lib)
target_include_directories(teleop_master_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(teleop_master_lib
  PUBLIC teleop::core teleop::kinematics teleop::dynamics teleop::control teleop::master_hw
  PUBLIC teleop::messages
  PRIVATE teleop::cueing teleop::dds nlohmann_json::nlohmann_json CLI11::CLI11)
teleop_set_warnings(teleop_master_lib)

add_executable(teleop-master src/main.cpp)
target_link_libraries(teleop-master PRIVATE teleop::master_lib teleop::dds_cli)
teleop_set_warnings(teleop-master)
install(TARGETS teleop-master RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)

# teleop-estop: an independent emergency-stop station (its own process and participant).
add_subdirectory(estop)

# Six emulated CiA 402 drives around the simulated platform, as their own process on SocketCAN.
add_executable(teleop-drive-emulator src/drive_emulator_main.cpp)
target_link_libraries(teleop-drive-emulator PRIVATE teleop::master_lib teleop::can CLI11::CLI11)
teleop_set_warnings(teleop-drive-emulator)
install(TARGETS teleop-drive-emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)
