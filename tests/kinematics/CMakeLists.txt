# Tests of common/kinematics, one file per topic, on the thesis platform of
# tests/support/thesis_platform.hpp. They need the kinematics library alone.
teleop_add_gtest(kinematics_tests
  SOURCES
    inverse_kinematics_test.cpp
    jacobian_test.cpp
    forward_kinematics_test.cpp
    forward_kinematics_failure_test.cpp
    workspace_test.cpp
    rotation_test.cpp
  LIBS teleop::kinematics teleop::test_thesis_platform)
