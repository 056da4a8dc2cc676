# The slave: a library with everything but main() (so tests reach it), the simulated vehicle
# behind the CAN protocol (its own library: the slave's control code never links it), and the
# two executables.
add_library(teleop_slave_lib
  src/attitude_estimator.cpp
  src/config_bounds.cpp
  src/safety_supervisor.cpp
  src/vehicle_io.cpp
  src/slave_config.cpp
  src/slave_controller.cpp)
add_library(teleop::slave_lib ALIAS teleop_slave_lib)
target_compile_features(teleop_slave_lib PUBLIC cxx_std_23)
target_include_directories(teleop_slave_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# PUBLIC: the headers take CanPort, PidGains, the message structs and (config_bounds.hpp)
# NumberRange.
target_link_libraries(teleop_slave_lib
  PUBLIC teleop::can teleop::control teleop::messages teleop::core)
teleop_set_warnings(teleop_slave_lib)

# The simulated vehicle behind the CAN protocol and the scripted driver: for the simulated run
# (in-process), the ECU emulator executable (a CAN peer on SocketCAN) and tests.
add_library(teleop_vehicle_sim
  sim/src/vehicle_emulator.cpp
  sim/src/scripted_driver.cpp)
add_library(teleop::vehicle_sim ALIAS teleop_vehicle_sim)
target_compile_features(teleop_vehicle_sim PUBLIC cxx_std_23)
target_include_directories(teleop_vehicle_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sim/include>)
target_link_libraries(teleop_vehicle_sim
  PUBLIC teleop::slave_lib teleop::can teleop::vehicle
  PRIVATE teleop::core)
teleop_set_warnings(teleop_vehicle_sim)

# The slave's DDS link: the driver controls in, the vehicle state out, on their own threads.
# DDS only here and in the app's wiring: the slave's control code never sees it.
add_library(teleop_slave_dds src/dds_link.cpp)
add_library(teleop::slave_dds ALIAS teleop_slave_dds)
target_compile_features(teleop_slave_dds PUBLIC cxx_std_23)
target_link_libraries(teleop_slave_dds
  PUBLIC teleop::slave_lib teleop::dds teleop::messages teleop::core
  PRIVATE Threads::Threads)
teleop_set_warnings(teleop_slave_dds)

add_executable(teleop-slave
  src/imu_watch.cpp
  src/main.cpp
  src/run_summary.cpp
  src/step_log.cpp)
target_link_libraries(teleop-slave PRIVATE
  teleop::slave_lib teleop::slave_dds teleop::vehicle_sim teleop::vehicle teleop::can
  teleop::core teleop::dds teleop::dds_cli nlohmann_json::nlohmann_json Threads::Threads)
teleop_set_warnings(teleop-slave)
install(TARGETS teleop-slave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT slave)

add_executable(teleop-vehicle-sim sim/vehicle_sim_main.cpp)
target_link_libraries(teleop-vehicle-sim PRIVATE
  teleop::slave_lib teleop::vehicle_sim teleop::vehicle teleop::can teleop::core CLI11::CLI11)
teleop_set_warnings(teleop-vehicle-sim)
install(TARGETS teleop-vehicle-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT slave)
