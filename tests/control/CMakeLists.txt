teleop_add_gtest(control_tests
  SOURCES pid_test.cpp motion_limiter_test.cpp
  LIBS teleop::control)
