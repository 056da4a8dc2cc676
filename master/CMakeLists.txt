add_subdirectory(hw)

# The master in three libraries (so that tests reach everything but main()), one include tree
# (include/teleop/master):
#   teleop::master_controller  the platform: configuration, controller, safety, setup, the rig
#                              and its 1 kHz run. No DDS, no JSON, no CLI11.
#   teleop::master_commands    the JSON Lines commands (kinematics, dynamics) and `analyze`.
#   teleop::master_lib         the live master (`drive`): its loop, supervisor, records, the
#                              control channel, and the DDS links.
add_library(teleop_master_controller
  src/dynamics_model.cpp
  src/gnuplot.cpp
  src/platform_config.cpp
  src/platform_controller.cpp
  src/platform_hardware.cpp
  src/platform_rig.cpp
  src/platform_run.cpp
  src/platform_safety.cpp
  src/platform_setup.cpp)
add_library(teleop::master_controller ALIAS teleop_master_controller)
target_include_directories(teleop_master_controller PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(teleop_master_controller PUBLIC cxx_std_23)
target_link_libraries(teleop_master_controller
  PUBLIC teleop::core teleop::kinematics teleop::dynamics teleop::control teleop::master_hw)
teleop_set_warnings(teleop_master_controller)

add_library(teleop_master_commands
  src/analyze_command.cpp
  src/dynamics_command.cpp
  src/json_lines.cpp
  src/kinematics_commands.cpp)
add_library(teleop::master_commands ALIAS teleop_master_commands)
target_compile_features(teleop_master_commands PUBLIC cxx_std_23)
# nlohmann_json is PUBLIC: json_lines.hpp hands the parsed commands on as JSON.
target_link_libraries(teleop_master_commands
  PUBLIC teleop::master_controller nlohmann_json::nlohmann_json)
teleop_set_warnings(teleop_master_commands)

add_library(teleop_master_lib
  src/control_channel.cpp
  src/dds_link.cpp
  src/drive_command.cpp
  src/drive_loop.cpp
  src/drive_record.cpp
  src/drive_summary.cpp
  src/drive_supervisor.cpp
  src/estop_publisher.cpp
  src/operator_publisher.cpp
  src/operator_stop.cpp
  src/platform_word.cpp
  src/vehicle_watch.cpp)
add_library(teleop::master_lib ALIAS teleop_master_lib)
target_compile_features(teleop_master_lib PUBLIC cxx_std_23)
# PUBLIC: the headers hold the washout (cueing), the message structs and the DDS adapter's
# readers and writers (whose headers name no Fast DDS type).
target_link_libraries(teleop_master_lib
  PUBLIC teleop::master_controller teleop::cueing teleop::messages teleop::dds
  PRIVATE nlohmann_json::nlohmann_json)
teleop_set_warnings(teleop_master_lib)

add_executable(teleop-master src/main.cpp)
target_link_libraries(teleop-master PRIVATE teleop::master_lib teleop::master_commands
  teleop::dds_cli)
teleop_set_warnings(teleop-master)
install(TARGETS teleop-master RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)

# teleop-estop: an independent emergency-stop station (its own process and participant).
add_subdirectory(estop)

# Six emulated CiA 402 drives around the simulated platform, as their own process on SocketCAN.
add_executable(teleop-drive-emulator src/drive_emulator_main.cpp)
target_link_libraries(teleop-drive-emulator PRIVATE teleop::master_controller teleop::can
  CLI11::CLI11)
teleop_set_warnings(teleop-drive-emulator)
install(TARGETS teleop-drive-emulator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT master)
