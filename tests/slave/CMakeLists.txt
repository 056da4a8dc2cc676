teleop_add_gtest(slave_tests
  SOURCES safety_supervisor_test.cpp
  LIBS teleop::slave_lib)
# Its own binary: it replaces the global operator new to count allocations.
teleop_add_gtest(slave_no_allocation_tests
  SOURCES no_allocation_test.cpp
  LIBS teleop::slave_lib)
