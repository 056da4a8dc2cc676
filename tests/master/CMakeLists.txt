teleop_add_gtest(master_config_tests SOURCES platform_config_test.cpp LIBS teleop::master_lib)
target_compile_definitions(master_config_tests PRIVATE
  TELEOP_DEFAULT_PLATFORM_CONFIG="${PROJECT_SOURCE_DIR}/deploy/config/platform.yaml")
