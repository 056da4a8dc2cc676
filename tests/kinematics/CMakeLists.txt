# Tests of common/kinematics, one file per topic. The round trips run on the default platform
# configuration, so they also check deploy/config/platform.yaml.
teleop_add_gtest(kinematics_tests
  SOURCES
    inverse_kinematics_test.cpp
    jacobian_test.cpp
    forward_kinematics_test.cpp
    forward_kinematics_failure_test.cpp
    workspace_test.cpp
  LIBS teleop::kinematics teleop::master_lib)
target_compile_definitions(kinematics_tests PRIVATE
  TELEOP_TEST_PLATFORM_YAML="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
