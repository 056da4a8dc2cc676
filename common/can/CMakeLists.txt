# teleop::can: CAN ports (SocketCAN and an in-process bus), E2E protection, and the vehicle's
# CAN protocol, whose table is the source of deploy/can/vehicle.dbc.
add_library(teleop_can
  src/can_frame.cpp
  src/in_process_can_bus.cpp
  src/socket_can_port.cpp
  src/e2e.cpp
  src/vehicle_protocol.cpp
  src/dbc_writer.cpp
  src/candump_log.cpp)
add_library(teleop::can ALIAS teleop_can)
target_compile_features(teleop_can PUBLIC cxx_std_23)
target_include_directories(teleop_can PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# teleop::core PUBLIC: the typed messages carry its RangeReading.
target_link_libraries(teleop_can PUBLIC teleop::core PRIVATE Threads::Threads)
teleop_set_warnings(teleop_can)

# Prints the DBC of the vehicle bus; deploy/can/vehicle.dbc is its output.
add_executable(teleop-can-dbc tools/teleop_can_dbc_main.cpp)
target_link_libraries(teleop-can-dbc PRIVATE teleop::can teleop::core)
teleop_set_warnings(teleop-can-dbc)
