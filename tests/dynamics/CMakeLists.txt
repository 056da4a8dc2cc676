# Tests of common/dynamics, one file per topic. They check the Newton-Euler inverse dynamics
# by physics (energy, power, static balance, virtual work), never by re-deriving its equations.
teleop_add_gtest(dynamics_tests
  SOURCES
    inverse_dynamics_static_test.cpp
    inverse_dynamics_power_test.cpp
    inverse_dynamics_symmetry_test.cpp
    inverse_dynamics_no_allocation_test.cpp
    platform_model_test.cpp
    pose_rates_test.cpp
  LIBS teleop::dynamics teleop::kinematics teleop::test_allocation_counter
       teleop::test_thesis_platform)
