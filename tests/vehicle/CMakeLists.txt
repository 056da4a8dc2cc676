teleop_add_gtest(vehicle_tests
  SOURCES
    vehicle_model_test.cpp
    motion_sensors_test.cpp
    ride_model_test.cpp
    road_test.cpp
    range_sensors_test.cpp
    vehicle_config_test.cpp
    scenario_test.cpp
  LIBS teleop::vehicle teleop::core teleop::test_config_error)
# The loaders' tests read the shipped files of deploy/.
target_compile_definitions(vehicle_tests PRIVATE
  TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Its own binary: it replaces the global operator new to count allocations.
teleop_add_gtest(vehicle_no_allocation_tests
  SOURCES no_allocation_test.cpp
  LIBS teleop::vehicle teleop::test_allocation_counter)
