teleop_add_gtest(slave_tests
  SOURCES safety_supervisor_test.cpp
  LIBS teleop::slave_lib)
