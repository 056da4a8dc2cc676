# Tests of common/dds: every one uses the loopback profile and its own domain id.

# Spawning and killing helper processes, shared with tests/spy.
add_library(teleop_test_process INTERFACE)
target_include_directories(teleop_test_process INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(teleop_dds_test_publisher test_publisher.cpp)
target_link_libraries(teleop_dds_test_publisher PRIVATE teleop::dds)
teleop_set_warnings(teleop_dds_test_publisher)

teleop_add_gtest(dds_roundtrip_test SOURCES roundtrip_test.cpp LIBS teleop::dds teleop_test_process)
