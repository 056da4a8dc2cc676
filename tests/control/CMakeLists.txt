teleop_add_gtest(control_tests
  SOURCES pid_test.cpp motion_limiter_test.cpp
  LIBS teleop::control)
# Its own binary: it replaces the global operator new to count allocations.
teleop_add_gtest(control_no_allocation_tests
  SOURCES no_allocation_test.cpp
  LIBS teleop::control teleop::test_allocation_counter)
