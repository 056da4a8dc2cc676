# Tests of common/can. The SocketCAN tests need a kernel with CAN: they are built here and run
# inside user-mode Linux by tests/uml.
teleop_add_gtest(can_tests
  SOURCES
    e2e_test.cpp
    vehicle_protocol_test.cpp
    in_process_can_bus_test.cpp
    error_frame_test.cpp
    dbc_writer_test.cpp
    candump_log_test.cpp
  LIBS teleop::can teleop::test_allocation_counter teleop::test_scratch_dir)
target_compile_definitions(can_tests PRIVATE
  TELEOP_VEHICLE_DBC="${PROJECT_SOURCE_DIR}/deploy/can/vehicle.dbc")

# The committed DBC must be what the protocol table generates.
add_test(NAME can.dbc_matches_table
  COMMAND teleop-can-dbc --check ${PROJECT_SOURCE_DIR}/deploy/can/vehicle.dbc)

# Needs vcan0 (and vcan1): not registered directly, see tests/uml/CMakeLists.txt.
add_executable(can_socketcan_tests socket_can_port_test.cpp)
target_link_libraries(can_socketcan_tests PRIVATE teleop::can GTest::gtest GTest::gtest_main)
teleop_set_warnings(can_socketcan_tests)
